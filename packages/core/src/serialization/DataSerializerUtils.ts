import { ClassMetadata, MemberMetadata, typeRegistry } from './metadata';

const metadataOf = (ctor: Function): ClassMetadata | undefined => typeRegistry().byCtor.get(ctor);

function nearestMetadata(ctor: Function): ClassMetadata | undefined {
    for (let c: any = ctor; c && c !== Object && c !== Function.prototype; c = Object.getPrototypeOf(c)) {
        const m = metadataOf(c);
        if (m) return m;
    }
    return undefined;
}

function isPlain(v: any): boolean {
    return v !== null && typeof v === 'object' && !Array.isArray(v) && Object.getPrototypeOf(v) === Object.prototype;
}

/**
 * Deep-merge decorator options (upstream's rule): `source` wins for plain values, nested plain
 * objects merge, arrays concatenate with `source`'s elements first and those of `target` that are
 * not in it after. Neither argument is changed.
 */
export function mergeOptions(target: Record<string, any> = {}, source: Record<string, any> = {}): Record<string, any> {
    const out: Record<string, any> = { ...target };
    for (const key of Object.keys(source)) {
        if (key === '__proto__' || key === 'constructor' || key === 'prototype') continue;
        const s = source[key];
        const t = target[key];
        if (Array.isArray(s)) {
            const rest = t === undefined ? [] : Array.isArray(t) ? t : [t];
            out[key] = [...s, ...rest.filter((x) => !s.includes(x))];
        } else if (isPlain(s)) {
            out[key] = mergeOptions(isPlain(t) ? t : {}, s);
        } else {
            out[key] = s;
        }
    }
    return out;
}

function fold(layers: Record<string, any>[] | undefined, into: Record<string, any>): Record<string, any> {
    for (const layer of layers ?? []) into = mergeOptions(into, layer);
    return into;
}

/** A member's declared type as upstream's metadata describes it: the constructor, and for collections their element types. */
export interface TypeDescriptor {
    /** Number, String, a registered class ..., or Array/Map/Set for collections. */
    ctor: Function;
    /** The element type of an Array or Set member. */
    elementType?: TypeDescriptor;
    /** The key type of a Map member. */
    keyType?: TypeDescriptor;
    /** The value type of a Map member. */
    valueType?: TypeDescriptor;
}

/** What a class's metadata says about one member (a read-only snapshot). */
export interface MemberMetadataView {
    /** Property name on the instance. */
    key: string;
    /** Key in the JSON document. */
    name: string;
    /** The member's options, deep-merged over the class chain (root first). */
    options: Record<string, any>;
    /** The declared type. */
    type(): TypeDescriptor;
}

/** What the registry knows about a class (a read-only snapshot: change it with the decorators). */
export interface ObjectMetadata {
    /** The class. */
    classType: Function;
    /** Its `__type` name. */
    name: string;
    /** The class options, deep-merged over the class chain (root first). */
    options: Record<string, any>;
    /** Members, inherited ones included, by JSON key. */
    dataMembers: Map<string, MemberMetadataView>;
    /** The class and its registered subclasses. */
    knownTypes: Set<Function>;
    /** Creates an empty instance, if the class has its own. */
    initializerCallback?: () => any;
}

function resolve(type: any): Function | undefined {
    if (type === undefined) return undefined;
    return type.prototype === undefined ? type() : type;
}

/** The class chain, root first: registered classes, and unregistered ones that declare members (as allMembers reads them). */
function chain(meta: ClassMetadata): ClassMetadata[] {
    const out: ClassMetadata[] = [];
    for (let c: any = meta.ctor; c && c !== Object && c !== Function.prototype; c = Object.getPrototypeOf(c)) {
        const m = metadataOf(c);
        const pending = typeRegistry().pending.get(c);
        if (m) out.unshift(m);
        else if (pending) out.unshift({ ctor: c, name: '', own: pending });
    }
    return out;
}

function descriptor(m: MemberMetadata): TypeDescriptor {
    const t = resolve(m.type) ?? Object;
    switch (m.kind) {
        case 'array':
            return { ctor: Array, elementType: { ctor: t } };
        case 'set':
            return { ctor: Set, elementType: { ctor: t } };
        case 'map':
            return { ctor: Map, keyType: { ctor: m.keyType ?? String }, valueType: { ctor: t } };
        default:
            return { ctor: t };
    }
}

function view(meta: ClassMetadata): ObjectMetadata {
    const classes = chain(meta);
    let options: Record<string, any> = {};
    for (const c of classes) options = fold(c.options, options);
    const byProp = new Map<string, MemberMetadata>();
    for (const c of classes) for (const m of c.own) byProp.set(m.prop, m);
    const dataMembers = new Map<string, MemberMetadataView>();
    for (const m of byProp.values()) {
        let memberOptions: Record<string, any> = {};
        for (const c of classes) {
            const own = c.own.find((x) => x.prop === m.prop);
            if (own) memberOptions = fold(own.options, memberOptions);
        }
        dataMembers.set(m.key, { key: m.prop, name: m.key, options: memberOptions, type: () => descriptor(m) });
    }
    const knownTypes = new Set<Function>();
    for (const other of typeRegistry().byCtor.values()) {
        if (other.ctor === meta.ctor || other.ctor.prototype instanceof meta.ctor) knownTypes.add(other.ctor);
    }
    return { classType: meta.ctor, name: meta.name, options, dataMembers, knownTypes, initializerCallback: meta.initializer };
}

function ctorOf(target: any): Function | undefined {
    if (target === null || target === undefined) return undefined;
    return typeof target === 'function' ? target : target.constructor;
}

/**
 * Introspection of the serialisation registry for modules that map objects to other formats
 * (RDF, SQL columns ...): a class's merged decorator options, its members with their options and
 * types, its registered subclasses. Each call returns a fresh snapshot; the decorators (also
 * applied again later, `SerializableMember({ rdf })(Class.prototype, 'prop')`) change it.
 *
 * @example
 * ```ts
 * @SerializableObject({ rdf: { type: 'sosa:Sensor' } })
 * class Sensor { @SerializableMember({ rdf: { predicate: 'rdfs:label' } }) label: string; }
 * DataSerializerUtils.getMetadata(Sensor).options.rdf.type;                       // 'sosa:Sensor'
 * DataSerializerUtils.getMetadata(Sensor).dataMembers.get('label').options.rdf;   // { predicate: ... }
 * ```
 */
export class DataSerializerUtils {
    /** The metadata of a class (or of an instance's class) if that class itself is registered. */
    public static getOwnMetadata(target: any): ObjectMetadata | undefined {
        const ctor = ctorOf(target);
        const meta = ctor && metadataOf(ctor);
        return meta ? view(meta) : undefined;
    }

    /** The metadata of a class, else that of its nearest registered ancestor. */
    public static getMetadata(target: any): ObjectMetadata | undefined {
        const ctor = ctorOf(target);
        const meta = ctor && nearestMetadata(ctor);
        return meta ? view(meta) : undefined;
    }

    /** The metadata of the top-most registered class in the target's class chain. */
    public static getRootMetadata(target: any): ObjectMetadata | undefined {
        let root: ClassMetadata | undefined;
        for (let c: any = ctorOf(target); c && c !== Object && c !== Function.prototype; c = Object.getPrototypeOf(c)) {
            root = metadataOf(c) ?? root;
        }
        return root ? view(root) : undefined;
    }

    /** The merged options of one member (by property name or JSON key), if the class has it. */
    public static getMemberOptions(target: any, property: string): Record<string, any> | undefined {
        const meta = DataSerializerUtils.getMetadata(target);
        if (!meta) return undefined;
        const member = meta.dataMembers.get(property) ?? Array.from(meta.dataMembers.values()).find((m) => m.key === property);
        return member?.options;
    }

    /** The options of the member marked `primaryKey: true`, if any. */
    public static getIdentifierMemberOptions(target: any): Record<string, any> | undefined {
        const meta = DataSerializerUtils.getMetadata(target);
        return meta ? Array.from(meta.dataMembers.values()).find((m) => m.options.primaryKey)?.options : undefined;
    }
}
