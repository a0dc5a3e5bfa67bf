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
}

const REGISTRY_KEY = Symbol.for('@openhps/core/serialization.registry');

/** The registry of serialisable classes, one per process (kept on globalThis). */
export interface TypeRegistry {
    byName: Map<string, ClassMetadata>;
    byCtor: Map<Function, ClassMetadata>;
    /** Members declared before their class decorator ran. */
    pending: Map<Function, MemberMetadata[]>;
}

/** The process-wide registry. */
export function registry(): TypeRegistry {
    const g = globalThis as any;
    if (!g[REGISTRY_KEY]) {
        g[REGISTRY_KEY] = { byName: new Map(), byCtor: new Map(), pending: new Map() } as TypeRegistry;
    }
    return g[REGISTRY_KEY];
}

/** Add member metadata for a class (before or after the class itself is registered). */
export function addMember(ctor: Function, member: MemberMetadata): void {
    const reg = registry();
    const meta = reg.byCtor.get(ctor);
    const list = meta ? meta.own : (reg.pending.get(ctor) ?? []);
    for (let proto = ctor; proto && proto !== Object && proto !== Function.prototype; proto = Object.getPrototypeOf(proto)) {
        const own = reg.byCtor.get(proto)?.own ?? reg.pending.get(proto) ?? [];
        const clash = own.find((m) => m.key === member.key && m.prop !== member.prop);
        if (clash) {
            throw new SerializationError(`${ctor.name}.${member.prop} and ${proto.name}.${clash.prop} have one JSON key "${member.key}"`);
        }
    }
    const existing = list.findIndex((m) => m.prop === member.prop);
    if (existing >= 0) list[existing] = member;
    else list.push(member);
    if (!meta) reg.pending.set(ctor, list);
    // invalidate cached inherited lists
    for (const m of reg.byCtor.values()) m.all = undefined;
}

/** Register a class under a `__type` name. */
export function addClass(ctor: Constructor, name: string, initializer?: () => any): ClassMetadata {
    const reg = registry();
    const other = reg.byName.get(name);
    if (other && other.ctor !== ctor) {
        // a second copy of the same module (e.g. CJS and ESM) re-registers: keep the first
        if (other.ctor.toString() !== ctor.toString()) {
            throw new Error(`Serializable type name "${name}" is already registered by another class`);
        }
    }
    let meta = reg.byCtor.get(ctor);
    if (!meta) {
        meta = { ctor, name, own: reg.pending.get(ctor) ?? [], initializer };
        reg.pending.delete(ctor);
        reg.byCtor.set(ctor, meta);
    } else {
        meta.name = name;
        if (initializer) meta.initializer = initializer;
    }
    if (!other) reg.byName.set(name, meta);
    for (const m of reg.byCtor.values()) m.all = undefined;
    return meta;
}

/** The metadata of a class, walking up the prototype chain to the nearest registered class. */
export function metadataOf(ctor: Function): ClassMetadata | undefined {
    return registry().byCtor.get(ctor);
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
