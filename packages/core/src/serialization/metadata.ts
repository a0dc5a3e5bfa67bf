import { SerializationError } from './SerializationError';

/** A class constructor. */
export type Constructor<T = any> = new (...args: any[]) => T;

/** What a member holds. */
export type MemberKind = 'value' | 'array' | 'map' | 'set';

/**
 * A member's declared type: a constructor (Number, String, Boolean, Object, a registered class,
 * a Unit class, Uint8Array ...) or a thunk returning one (for classes declared later in a file).
 */
export type TypeReference = Function | (() => Function);

/** Metadata of one serialisable member. */
export interface MemberMetadata {
    /** Property name on the instance. */
    prop: string;
    /** Key in the JSON document. */
    key: string;
    kind: MemberKind;
    /** Declared type (of the elements for arrays and sets, of the values for maps). */
    type?: TypeReference;
    /** Declared key type of a map (String or Number). */
    keyType?: Function;
    /**
     * The options of this class's own decorations of the member, one entry per decoration in
     * order; modules keep their own keys here (`@SerializableMember({ rdf })`). Merged by
     * `DataSerializerUtils` (the upstream add-on).
     */
    options?: Record<string, any>[];
    /** The type came from TypeScript's `design:type`, not from the decorator's arguments. */
    inferredType?: boolean;
    /** Writes the member's value (code, never read from a document). */
    serializer?: (value: any, params: { fallback: (value: any, type?: Function) => any }) => any;
    /** Reads the member's value from its JSON (code, never read from a document). */
    deserializer?: (json: any, params: { fallback: (json: any, type?: Function) => any }) => any;
}

/** Metadata of one serialisable class. */
export interface ClassMetadata {
    ctor: Constructor;
    /** The `__type` name, unique in the registry. */
    name: string;
    /** Members declared on this class itself. */
    own: MemberMetadata[];
    /** Members including inherited ones, computed on first use. */
    all?: MemberMetadata[];
    /** Creates an empty instance; default `new ctor()`. */
    initializer?: () => any;
    /** The options of this class's own `@SerializableObject` decorations, one entry per decoration. */
    options?: Record<string, any>[];
    /** Writes an instance (a registration with a custom serializer); the `__type` key is added. */
    serializer?: (value: any, params: { fallback: (value: any, type?: Function) => any }) => any;
    /** Creates an instance from its JSON (without `__type`); must return an instance of `ctor`. */
    deserializer?: (json: any, params: { fallback: (json: any, type?: Function) => any }) => any;
}

const REGISTRY_KEY = Symbol.for('@openhps/core/serialization.registry');

/** The registry of serialisable classes, one per process (kept on globalThis). */
export interface TypeRegistry {
    byName: Map<string, ClassMetadata>;
    byCtor: Map<Function, ClassMetadata>;
    /** Members declared before their class decorator ran. */
    pending: Map<Function, MemberMetadata[]>;
}

/** The process-wide registry of serialisable classes (read by DataSerializerUtils, the upstream add-on). */
export function registry(): TypeRegistry {
    const g = globalThis as any;
    if (!g[REGISTRY_KEY]) {
        g[REGISTRY_KEY] = { byName: new Map(), byCtor: new Map(), pending: new Map() } as TypeRegistry;
    }
    return g[REGISTRY_KEY];
}

/** The process-wide registry under its public name (for DataSerializerUtils in the upstream add-on). */
export const typeRegistry = registry;

/** Add member metadata for a class (before or after the class itself is registered). */
export function addMember(ctor: Function, member: MemberMetadata): void {
    const reg = registry();
    const meta = reg.byCtor.get(ctor);
    const list = meta ? meta.own : (reg.pending.get(ctor) ?? []);
    // the member as this class or its nearest ancestor declares it (a decoration again)
    let before: MemberMetadata | undefined;
    for (let proto = ctor; proto && proto !== Object && proto !== Function.prototype; proto = Object.getPrototypeOf(proto)) {
        for (const m of reg.byCtor.get(proto)?.own ?? reg.pending.get(proto) ?? []) {
            if (m.key === member.key && m.prop !== member.prop) {
                throw new SerializationError(`${ctor.name}.${member.prop} and ${proto.name}.${m.prop} have one JSON key "${member.key}"`);
            }
            if (m.prop === member.prop) before ??= m;
        }
    }
    const existing = before ? list.indexOf(before) : -1;
    // decorated again (options only, or from a subclass): the declared type stays, options add up
    // (own options only for a subclass: the inherited member's are folded in when read)
    const merged: MemberMetadata = before
        ? {
              ...before,
              ...(member.inferredType ? { key: member.key } : member),
              options: existing >= 0 ? [...(before.options ?? []), ...(member.options ?? [])] : member.options,
              serializer: member.serializer ?? before.serializer,
              deserializer: member.deserializer ?? before.deserializer,
          }
        : member;
    if (existing >= 0) list[existing] = merged;
    else list.push(merged);
    if (!meta) reg.pending.set(ctor, list);
    // invalidate cached inherited lists
    for (const m of reg.byCtor.values()) m.all = undefined;
}

/** What a class registration may add besides its name. */
export interface ClassExtras {
    initializer?: () => any;
    /** Decorator options, added to the class's own ones. */
    options?: Record<string, any>;
    serializer?: ClassMetadata['serializer'];
    deserializer?: ClassMetadata['deserializer'];
}

/**
 * Register a class under a `__type` name (or again, to add options: without a name a registered
 * class keeps its own). A second copy of the same module (CJS and ESM) is the same class; another
 * class under a taken name is an error.
 */
export function addClass(ctor: Constructor, name: string | undefined, extras: ClassExtras & { options?: any } = {}): ClassMetadata {
    const reg = registry();
    let meta = reg.byCtor.get(ctor);
    name ??= meta?.name ?? ctor.name;
    const other = reg.byName.get(name);
    if (other && other.ctor !== ctor && other.ctor.toString() !== ctor.toString()) {
        throw new SerializationError(`Serializable type name "${name}" is already registered by another class`);
    }
    if (!meta) {
        meta = { ctor, name, own: reg.pending.get(ctor) ?? [] };
        reg.pending.delete(ctor);
        reg.byCtor.set(ctor, meta);
    } else if (reg.byName.get(meta.name) === meta) {
        reg.byName.delete(meta.name);
    }
    meta.name = name;
    for (const k of ['initializer', 'serializer', 'deserializer'] as const) if (extras[k]) meta[k] = extras[k] as any;
    if (extras.options) (meta.options ??= []).push(extras.options);
    // (a class registered again under its own name was taken out of the lookup just above)
    if (!other || other === meta) reg.byName.set(name, meta);
    for (const m of reg.byCtor.values()) m.all = undefined;
    return meta;
}

/** The metadata of a registered class (the class itself, not its ancestors). */
export function metadataOf(ctor: Function): ClassMetadata | undefined {
    return registry().byCtor.get(ctor);
}

/**
 * The metadata of a class or of its nearest registered ancestor: an undecorated subclass of a
 * serialisable class is written as that ancestor (its own undeclared properties are not data).
 */
export function nearestMetadata(ctor: Function): ClassMetadata | undefined {
    const byCtor = registry().byCtor;
    for (let c = ctor; c && c !== Object && c !== Function.prototype; c = Object.getPrototypeOf(c)) {
        const m = byCtor.get(c);
        if (m) return m;
    }
    return undefined;
}

/** All members of a registered class including inherited ones (subclass members override). */
export function allMembers(meta: ClassMetadata): MemberMetadata[] {
    if (meta.all) return meta.all;
    const chain: ClassMetadata[] = [];
    let proto = meta.ctor;
    while (proto && proto !== Object && proto !== Function.prototype) {
        const m = registry().byCtor.get(proto);
        const pending = registry().pending.get(proto);
        if (m) chain.unshift(m);
        else if (pending) chain.unshift({ ctor: proto as Constructor, name: '', own: pending });
        proto = Object.getPrototypeOf(proto);
    }
    const byProp = new Map<string, MemberMetadata>();
    for (const c of chain) for (const mem of c.own) byProp.set(mem.prop, mem);
    meta.all = Array.from(byProp.values());
    return meta.all;
}
