import {
    allMembers,
    ClassMetadata,
    Constructor,
    MemberMetadata,
    metadataOf,
    nearestMetadata,
    registry,
    TypeReference,
    addClass,
    addMember,
} from './metadata';
import { DeserializationError } from './DeserializationError';
import { SerializationError } from './SerializationError';
import { Unit } from '../units';

/**
 * A unit written where no unit type is declared (at the top level, in untyped data) is
 * `{ name, __type: 'Unit' }`; upstream documents name the unit's class (`'LengthUnit'`). Any such
 * name that is not a registered class reads the registered unit of that name.
 */
const UNIT_TYPE = /^[A-Za-z]*Unit$/;

/** Keys that are never read from a document: they could reach an object's prototype. */
const FORBIDDEN = new Set(['__proto__', 'constructor', 'prototype']);

/** A JSON-compatible value. */
export type Serialized = any;

function resolve(type: TypeReference | undefined): Function | undefined {
    if (type === undefined) return undefined;
    // arrow-function thunks have no prototype; classes and built-in constructors do
    return (type as any).prototype === undefined ? (type as () => Function)() : type;
}

const TYPED_ARRAYS: Record<string, any> = {
    Uint8Array,
    Int8Array,
    Uint16Array,
    Int16Array,
    Uint32Array,
    Int32Array,
    Float32Array,
    Float64Array,
    Uint8ClampedArray,
};

function toBase64(bytes: Uint8Array): string {
    if (typeof Buffer !== 'undefined') return Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength).toString('base64');
    let s = '';
    for (let i = 0; i < bytes.length; i++) s += String.fromCharCode(bytes[i]);
    return btoa(s);
}

/**
 * Base64 text (the standard alphabet, padding optional). Anything else is refused: Node's Buffer
 * would skip the invalid characters, a browser's atob throws a DOMException.
 */
const BASE64 = /^(?:[A-Za-z0-9+/]{4})*(?:[A-Za-z0-9+/]{2}(?:==)?|[A-Za-z0-9+/]{3}=?)?$/;

function fromBase64(s: string, path: string): Uint8Array {
    if (!BASE64.test(s)) throw new DeserializationError('Invalid base64 text', path);
    if (typeof Buffer !== 'undefined') {
        const b = Buffer.from(s, 'base64');
        return new Uint8Array(b.buffer, b.byteOffset, b.byteLength);
    }
    const bin = atob(s);
    const out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out;
}

/** Options of a registration made in code rather than with decorators. */
export interface TypeRegistration<T = any> {
    /**
     * The `__type` name (give it explicitly: class names do not survive minification). Default:
     * the name the class is registered under, else its class name.
     */
    name?: string;
    /**
     * Members: property name to declared type, or member metadata (`{ kind: 'array', type: Number }`);
     * other keys of such an object are kept as the member's options (see SerializableMemberOptions).
     */
    members?: Record<string, TypeReference | (Partial<MemberMetadata> & Record<string, any>)>;
    /** Creates an empty instance. */
    initializer?: () => T;
    /**
     * Writes an instance yourself (for classes whose state is not in members); the result must be
     * JSON data. An object result gets the `__type` key like any registered object.
     */
    serializer?: (value: T, params: { fallback: (value: any, type?: Function) => any }) => any;
    /**
     * Creates an instance from the JSON `serializer` wrote (without `__type`). It must return an
     * instance of the class (or null/undefined); anything else is a DeserializationError.
     */
    deserializer?: (json: any, params: { fallback: (json: any, type?: Function) => any }) => T | null | undefined;
}

/**
 * Serialises registered objects (frames, data objects, positions, units, your own classes) to
 * plain JSON and back. Every object whose class differs from the declared type, and every
 * top-level object, carries a `__type` key; units are written by name (`{ name }`, with
 * `__type: 'Unit'` where no unit type is declared) and read back as the registered unit.
 *
 * Deserialisation is safe for untrusted input: it only constructs registered classes, rejects
 * `__proto__`/`constructor`/`prototype` keys, checks member types, and throws a
 * {@link DeserializationError} naming the JSON path of the first problem.
 *
 * @example
 * ```ts
 * const json = DataSerializer.serialize(frame);          // plain object
 * const copy = DataSerializer.deserialize<DataFrame>(json);
 * const text = DataSerializer.stringify(frame);          // JSON string
 * ```
 */
export class DataSerializer {
    /**
     * Register a class in code (for classes you cannot decorate, such as three.js types or a class
     * of another library), or register again a class that {@link unregisterType} removed.
     *
     * @example
     * ```ts
     * DataSerializer.registerType(Color, {
     *     name: 'Color',
     *     serializer: (c) => ({ hex: c.hex }),
     *     deserializer: (json) => new Color(json.hex),
     * });
     * ```
     */
    public static registerType<T>(ctor: Constructor<T>, registration: TypeRegistration<T> = {}): void {
        for (const [prop, spec] of Object.entries(registration.members ?? {})) {
            const { key, name, kind, type, keyType, serializer, deserializer, ...options }: Partial<MemberMetadata> & Record<string, any> =
                typeof spec === 'function' ? { type: spec as TypeReference } : spec;
            addMember(ctor, {
                prop,
                key: key ?? name ?? prop,
                kind: kind ?? 'value',
                type,
                keyType,
                options: [options],
                serializer,
                deserializer,
            });
        }
        addClass(ctor as Constructor, registration.name, registration);
    }

    /**
     * Take a class out of the name lookup: documents naming it are rejected from now on (its
     * members stay known, so its instances still serialise). `registerType(ctor)` undoes it.
     * Unknown classes are ignored.
     */
    public static unregisterType(ctor: Function): void {
        const meta = metadataOf(ctor);
        if (meta && registry().byName.get(meta.name) === meta) registry().byName.delete(meta.name);
    }

    /** The registered class of a `__type` name, if any (the first one when two classes share it). */
    public static findTypeByName(name: string): Constructor | undefined {
        return registry().byName.get(name)?.ctor;
    }

    /** The `__type` name of a registered class, if any. */
    public static typeName(ctor: Function): string | undefined {
        return metadataOf(ctor)?.name;
    }

    /** Every registered `__type` name. */
    public static get knownTypes(): string[] {
        return Array.from(registry().byName.keys());
    }

    /** Whether a class is registered. */
    public static isRegistered(ctor: Function): boolean {
        return metadataOf(ctor) !== undefined;
    }

    /**
     * Serialise a value: a registered object, an array of them, or plain data.
     * @param value what to serialise
     */
    public static serialize<T>(value: T): Serialized {
        return serializeValue(value, undefined, true, new Set());
    }

    /** Serialise to a JSON string. */
    public static stringify<T>(value: T): string {
        return JSON.stringify(DataSerializer.serialize(value));
    }

    /**
     * Turn a serialised document back into objects.
     * @param json the document (a parsed object or array)
     * @param type the expected class; required when the document has no top-level `__type`
     * @throws DeserializationError for an unknown type, a forbidden key or a wrong member type
     */
    public static deserialize<T = any>(json: Serialized, type?: Constructor<T>): T {
        if (Array.isArray(json)) {
            return json.map((item, i) => deserializeValue(item, type, `$[${i}]`, true)) as any;
        }
        return deserializeValue(json, type, '$', true);
    }

    /** Parse a JSON string and deserialise it. Truncated text is a DeserializationError. */
    public static parse<T = any>(text: string, type?: Constructor<T>): T {
        let json: any;
        try {
            json = JSON.parse(text);
        } catch (e) {
            throw new DeserializationError(`Invalid JSON (${(e as Error).message})`, '$', e);
        }
        return DataSerializer.deserialize(json, type);
    }
}

function serializeObject(value: any, meta: ClassMetadata, declared: Function | undefined, top: boolean, seen: Set<any>): any {
    if (seen.has(value)) throw new SerializationError(`Cycle detected while serialising ${meta.name}`);
    if (meta.serializer) {
        seen.add(value);
        const custom = meta.serializer(value, { fallback: (v, t) => serializeValue(v, t, false, seen) });
        seen.delete(value);
        if (custom !== null && typeof custom === 'object' && !Array.isArray(custom) && (top || declared !== meta.ctor)) {
            return { ...custom, __type: meta.name };
        }
        return custom;
    }
    seen.add(value);
    const out: any = {};
    const members = allMembers(meta);
    for (let i = 0; i < members.length; i++) {
        const m = members[i];
        const v = value[m.prop];
        if (v === undefined) continue;
        const x = serializeMember(v, m, seen);
        if (x !== undefined) out[m.key] = x;
    }
    if (top || declared !== meta.ctor) out.__type = meta.name;
    seen.delete(value);
    return out;
}

function serializeMember(v: any, m: MemberMetadata, seen: Set<any>): any {
    if (m.serializer) return m.serializer(v, { fallback: (x, t) => serializeValue(x, t, false, seen) });
    if (v === null) return null;
    switch (m.kind) {
        case 'array': {
            const t = resolve(m.type);
            const arr = new Array(v.length);
            for (let i = 0; i < v.length; i++) arr[i] = serializeValue(v[i], t, false, seen);
            return arr;
        }
        case 'set': {
            const t = resolve(m.type);
            return Array.from(v as Set<any>, (x) => serializeValue(x, t, false, seen));
        }
        case 'map': {
            const t = resolve(m.type);
            const obj: any = {};
            for (const [k, x] of v as Map<any, any>) obj[String(k)] = serializeValue(x, t, false, seen);
            return obj;
        }
        default: {
            const t = resolve(m.type);
            if (t === Number && typeof v !== 'number') {
                throw new SerializationError(`${m.prop}: expected a number`);
            }
            return serializeValue(v, t, false, seen);
        }
    }
}

function serializeValue(v: any, declared: Function | undefined, top: boolean, seen: Set<any>): any {
    if (v === null || v === undefined) return v;
    const t = typeof v;
    if (t === 'number' || t === 'string' || t === 'boolean') return v;
    if (t === 'bigint') return v.toString();
    if (t === 'function' || t === 'symbol') return undefined;
    if (v instanceof Unit) return isUnitType(declared) ? { name: v.name } : { name: v.name, __type: 'Unit' };
    const meta = nearestMetadata(v.constructor);
    if (meta) return serializeObject(v, meta, declared, top, seen);
    if (Array.isArray(v)) return v.map((x) => serializeValue(x, undefined, top, seen));
    if (ArrayBuffer.isView(v)) {
        const bytes = new Uint8Array(v.buffer, v.byteOffset, v.byteLength);
        return declared === v.constructor ? toBase64(bytes) : { __bytes: toBase64(bytes), __array: v.constructor.name };
    }
    if (v instanceof Map) {
        const obj: any = {};
        for (const [k, x] of v) obj[String(k)] = serializeValue(x, undefined, false, seen);
        return obj;
    }
    if (v instanceof Set) return Array.from(v, (x) => serializeValue(x, undefined, false, seen));
    if (v instanceof Date) return v.toISOString();
    // plain data (or an unregistered class: its own enumerable data only)
    if (seen.has(v)) throw new SerializationError('Cycle detected while serialising plain data');
    seen.add(v);
    const out: any = {};
    for (const k of Object.keys(v)) {
        const x = serializeValue(v[k], undefined, false, seen);
        if (x !== undefined) out[k] = x;
    }
    seen.delete(v);
    return out;
}

function isUnitType(declared: Function | undefined): boolean {
    return declared !== undefined && (declared === Unit || declared.prototype instanceof Unit);
}

function typeLabel(v: any): string {
    return v === null ? 'null' : Array.isArray(v) ? 'array' : typeof v;
}

function deserializeValue(json: any, declared: Function | undefined, path: string, top = false): any {
    if (json === undefined) return undefined;
    if (declared === Number) {
        // null and non-finite numbers (1e400 parses to Infinity) would bypass the setters' own validation
        if (typeof json !== 'number') throw new DeserializationError(`Expected a number, got ${typeLabel(json)}`, path);
        if (!Number.isFinite(json)) throw new DeserializationError(`Expected a finite number, got ${json}`, path);
        return json;
    }
    if (json === null) return null;
    const t = typeof json;
    if (declared === String) {
        if (t !== 'string') throw new DeserializationError(`Expected a string, got ${typeLabel(json)}`, path);
        return json;
    }
    if (declared === Boolean) {
        if (t !== 'boolean') throw new DeserializationError(`Expected a boolean, got ${typeLabel(json)}`, path);
        return json;
    }
    if (declared && TYPED_ARRAYS[declared.name] === declared) {
        if (t === 'string') return bytesTo(declared, fromBase64(json, path), path);
        if (t === 'object' && typeof json.__bytes === 'string') return bytesTo(declared, fromBase64(json.__bytes, path), path);
        throw new DeserializationError(`Expected base64 bytes for ${declared.name}`, path);
    }
    if (isUnitType(declared)) {
        if (t !== 'object' || typeof json.name !== 'string') throw new DeserializationError('Expected a unit { name }', path);
        const unit = Unit.findByName(json.name);
        if (!unit) throw new DeserializationError(`Unknown unit "${json.name}"`, path);
        if (declared && !(unit instanceof (declared as any))) {
            throw new DeserializationError(`Unit "${json.name}" is not a ${declared.name}`, path);
        }
        return unit;
    }
    if (t !== 'object' && declared && metadataOf(declared)?.deserializer) {
        return custom(metadataOf(declared)!, json, path);
    }
    if (t !== 'object') {
        if (declared === undefined || declared === Object) return json;
        throw new DeserializationError(`Expected an object of type ${nameOf(declared)}, got ${typeLabel(json)}`, path);
    }
    if (Array.isArray(json)) {
        if (declared !== undefined && declared !== Object && declared !== Array) {
            throw new DeserializationError(`Expected an object of type ${nameOf(declared)}, got array`, path);
        }
        return json.map((x, i) => deserializeValue(x, undefined, `${path}[${i}]`));
    }
    const typeName = json.__type;
    let meta: ClassMetadata | undefined;
    if (typeName !== undefined) {
        if (typeof typeName !== 'string') throw new DeserializationError('__type must be a string', `${path}.__type`);
        meta = registry().byName.get(typeName);
        if (!meta) {
            // a unit where no type is declared: { name, __type: 'Unit' } (or upstream's 'LengthUnit', ...)
            if (!declared && UNIT_TYPE.test(typeName)) return deserializeValue(json, Unit, path);
            throw new DeserializationError(`Unknown type "${typeName}"`, `${path}.__type`);
        }
        if (declared && declared !== Object && meta.ctor !== declared && !(meta.ctor.prototype instanceof declared)) {
            throw new DeserializationError(`Type "${typeName}" is not a ${nameOf(declared)}`, `${path}.__type`);
        }
    } else if (declared && declared !== Object) {
        meta = metadataOf(declared);
        if (!meta) throw new DeserializationError(`Type ${nameOf(declared)} is not registered as serialisable`, path);
    } else if (top) {
        throw new DeserializationError('The document has no __type and no expected type was given', path);
    }
    if (!meta) {
        if (typeof json.__bytes === 'string' && typeof json.__array === 'string' && TYPED_ARRAYS[json.__array]) {
            return bytesTo(TYPED_ARRAYS[json.__array], fromBase64(json.__bytes, path), path);
        }
        return plainCopy(json, path);
    }
    const keys = Object.keys(json);
    for (let i = 0; i < keys.length; i++) {
        if (FORBIDDEN.has(keys[i])) throw new DeserializationError(`Forbidden key "${keys[i]}"`, `${path}.${keys[i]}`);
    }
    if (meta.deserializer) {
        const { __type: _type, ...rest } = json;
        return custom(meta, rest, path);
    }
    const instance = meta.initializer ? meta.initializer() : new meta.ctor();
    const members = allMembers(meta);
    for (let i = 0; i < members.length; i++) {
        const m = members[i];
        const v = json[m.key];
        if (v === undefined) continue;
        instance[m.prop] = deserializeMember(v, m, `${path}.${m.key}`);
    }
    return instance;
}

function bytesTo(ctor: any, bytes: Uint8Array, path: string): any {
    const size = ctor.BYTES_PER_ELEMENT ?? 1;
    if (bytes.byteLength % size !== 0) throw new DeserializationError(`Byte length ${bytes.byteLength} is not a multiple of ${size}`, path);
    const copy = new Uint8Array(bytes.byteLength);
    copy.set(bytes);
    return new ctor(copy.buffer, 0, bytes.byteLength / size);
}

function custom(meta: ClassMetadata, json: any, path: string): any {
    const out = meta.deserializer!(json, { fallback: (x, t) => deserializeValue(x, t, path) });
    if (out !== null && out !== undefined && !(out instanceof meta.ctor)) {
        throw new DeserializationError(`Deserializer of ${meta.name} returned another type`, path);
    }
    return out;
}

function deserializeMember(v: any, m: MemberMetadata, path: string): any {
    if (m.deserializer) return m.deserializer(v, { fallback: (x, t) => deserializeValue(x, t, path) });
    if (v === null) {
        if (m.kind === 'value' && resolve(m.type) === Number) throw new DeserializationError('Expected a number, got null', path);
        return null;
    }
    switch (m.kind) {
        case 'array': {
            if (!Array.isArray(v)) throw new DeserializationError(`Expected an array, got ${typeLabel(v)}`, path);
            // an undefined entry (possible in an in-memory document, never in JSON) is absent
            const t = resolve(m.type);
            const arr = [];
            for (let i = 0; i < v.length; i++) if (v[i] !== undefined) arr.push(deserializeValue(v[i], t, `${path}[${i}]`));
            return arr;
        }
        case 'set': {
            if (!Array.isArray(v)) throw new DeserializationError(`Expected an array, got ${typeLabel(v)}`, path);
            const t = resolve(m.type);
            return new Set(v.map((x, i) => deserializeValue(x, t, `${path}[${i}]`)));
        }
        case 'map': {
            if (typeof v !== 'object' || Array.isArray(v)) throw new DeserializationError(`Expected an object, got ${typeLabel(v)}`, path);
            const t = resolve(m.type);
            const map = new Map();
            for (const k of Object.keys(v)) {
                if (FORBIDDEN.has(k)) throw new DeserializationError(`Forbidden key "${k}"`, `${path}.${k}`);
                const key = m.keyType === Number ? Number(k) : k;
                map.set(key, deserializeValue(v[k], t, `${path}.${k}`));
            }
            return map;
        }
        default:
            return deserializeValue(v, resolve(m.type), path);
    }
}

function plainCopy(json: any, path: string): any {
    const out: any = {};
    for (const k of Object.keys(json)) {
        if (FORBIDDEN.has(k)) throw new DeserializationError(`Forbidden key "${k}"`, `${path}.${k}`);
        out[k] = deserializeValue(json[k], undefined, `${path}.${k}`);
    }
    return out;
}

function nameOf(f: Function): string {
    return metadataOf(f)?.name ?? f.name;
}
