import 'reflect-metadata';
import { addClass, addMember, Constructor, MemberMetadata, TypeReference } from './metadata';

/** Options of {@link SerializableObject}. */
export interface SerializableObjectOptions<T = any> {
    /**
     * The `__type` name. Give it explicitly in code that will be minified: the default is the
     * class name, which minifiers rename.
     */
    name?: string;
    /** Creates an empty instance when deserialising. Default: `new Class()`. */
    initializer?: () => T;
    /**
     * Other keys are kept as the class's options for modules that read them (upstream's
     * extension point, e.g. an RDF type), deep-merged with earlier decorations of the class and
     * inherited by subclasses (see `DataSerializerUtils.getMetadata`).
     */
    [key: string]: any;
}

/** Options of {@link SerializableMember} and its variants. */
export interface SerializableMemberOptions {
    /** Declared type; default from TypeScript's decorator metadata (`design:type`). */
    type?: TypeReference;
    /** Key in the JSON document; default the property name. */
    name?: string;
    /** Writes the value (your code; the result must be JSON data). */
    serializer?: (value: any, params: { fallback: (value: any, type?: Function) => any }) => any;
    /** Reads the value from its JSON (your code; documents never carry code). */
    deserializer?: (json: any, params: { fallback: (json: any, type?: Function) => any }) => any;
    /** Marks the member that identifies an object (read by storage modules). */
    primaryKey?: boolean;
    /**
     * Other keys are kept as the member's options for modules that read them, deep-merged when the
     * member is decorated again (also from a subclass, or after the class was declared).
     */
    [key: string]: any;
}

function memberOptions(options: SerializableMemberOptions): Record<string, any>[] {
    const { type: _t, ...rest } = options;
    return [rest];
}

/**
 * Register a class as serialisable. Deserialisation only ever constructs registered classes.
 *
 * @example
 * ```ts
 * @SerializableObject()
 * class RFDataObject extends DataObject {
 *   @SerializableMember() txPower: number;
 * }
 * DataSerializer.deserialize(DataSerializer.serialize(new RFDataObject())); // an RFDataObject
 * ```
 */
export function SerializableObject<T>(options: SerializableObjectOptions<T> = {}): ClassDecorator {
    return (target: any) => {
        addClass(target as Constructor, options.name, { initializer: options.initializer, options });
    };
}

function design(target: any, prop: string | symbol): any {
    return (Reflect as any).getMetadata?.('design:type', target, prop);
}

/**
 * Mark a property (or accessor) as serialisable. Its type comes from the decorator metadata
 * TypeScript emits; give it where that is not available (tsx/esbuild, thunks for later classes),
 * either as the first argument, as upstream's API has it, or as `{ type }`.
 * Two members of a class (inherited ones included) with the same JSON key are an error when
 * the second is decorated.
 *
 * @example
 * ```ts
 * class Reading {
 *   @SerializableMember(String) first: string;                 // a type
 *   @SerializableMember({ name: 'b' }) second: string;         // options: JSON key "b"
 *   @SerializableMember(Number, { name: 'v' }) value: number;  // a type and options
 * }
 * ```
 * @throws SerializationError when the member's JSON key is already used by another member
 */
export function SerializableMember(
    typeOrOptions: TypeReference | SerializableMemberOptions = {},
    moreOptions: Omit<SerializableMemberOptions, 'type'> = {},
): PropertyDecorator {
    const options: SerializableMemberOptions =
        typeof typeOrOptions === 'function' ? { ...moreOptions, type: typeOrOptions } : { ...moreOptions, ...(typeOrOptions ?? {}) };
    return (target: any, prop: string | symbol) => {
        const name = String(prop);
        const type = options.type ?? design(target, prop);
        addMember(target.constructor, {
            prop: name,
            key: options.name ?? name,
            kind: type === Array ? 'array' : type === Map ? 'map' : type === Set ? 'set' : 'value',
            type: type === Array || type === Map || type === Set ? Object : type,
            inferredType: options.type === undefined,
            options: memberOptions(options),
            serializer: options.serializer,
            deserializer: options.deserializer,
        });
    };
}

function extras(options: SerializableMemberOptions): Pick<MemberMetadata, 'options' | 'serializer' | 'deserializer'> {
    return { options: memberOptions(options), serializer: options.serializer, deserializer: options.deserializer };
}

/** Mark an array property whose elements are of `type`. */
export function SerializableArrayMember(type: TypeReference, options: Omit<SerializableMemberOptions, 'type'> = {}): PropertyDecorator {
    return (target: any, prop: string | symbol) => {
        addMember(target.constructor, { ...extras(options), prop: String(prop), key: options.name ?? String(prop), kind: 'array', type });
    };
}

/** Mark a Set property whose elements are of `type`. */
export function SerializableSetMember(type: TypeReference, options: Omit<SerializableMemberOptions, 'type'> = {}): PropertyDecorator {
    return (target: any, prop: string | symbol) => {
        addMember(target.constructor, { ...extras(options), prop: String(prop), key: options.name ?? String(prop), kind: 'set', type });
    };
}

/** Mark a Map property with keys of `keyType` (String or Number) and values of `valueType`. */
export function SerializableMapMember(
    keyType: typeof String | typeof Number,
    valueType: TypeReference,
    options: Omit<SerializableMemberOptions, 'type'> = {},
): PropertyDecorator {
    return (target: any, prop: string | symbol) => {
        addMember(target.constructor, {
            ...extras(options),
            prop: String(prop),
            key: options.name ?? String(prop),
            kind: 'map',
            type: valueType,
            keyType,
        });
    };
}
