/**
 * Upstream OpenHPS 1.x names, kept so that code written for upstream runs unchanged. Every export
 * here is deprecated: its doc comment names what to use instead. Where a name kept its spelling but
 * changed its meaning, the new form is accepted too or the old one is rejected with a typed error.
 *
 * @module compat
 */
import { MergeNode, MergeOptions } from '../nodes/shapes/MergeNode';
import { CloneNode } from '../nodes/shapes/CloneNode';
import { DelayNode } from '../nodes/shapes/DelayNode';
import { PropertyFilterNode } from '../nodes/processing/filters/PropertyFilterNode';
import { DataFrame } from '../data/DataFrame';
import { DataObject } from '../data/object/DataObject';
import { PushOptions } from '../graph/options';
import { TimeUnit } from '../units/TimeUnit';
import { TimeService } from '../services/TimeService';
import { TemperatureUnit } from '../units/TemperatureUnit';
import { Unit } from '../units/Unit';
import { SerializableMember, SerializableMemberOptions, SerializableObject } from '../serialization/decorators';
import { DataSerializer } from '../serialization/DataSerializer';
import { SerializationError } from '../serialization/SerializationError';
import type { Constructor } from '../serialization/metadata';
import { DataSerializerUtils, ObjectMetadata } from '../serialization/DataSerializerUtils';
import { RelativePosition } from '../data/position/RelativePosition';
import { AngularVelocity } from '../data/values/AngularVelocity';
import { LinearVelocity } from '../data/values/LinearVelocity';
import { matchesQuery, FilterQuery } from '../services/Query';
import { deepClone } from '../utils/deepClone';
import { generateUUID } from '../utils/uuid';
import { InvalidValueError, ServiceNotFoundError } from '../utils/errors';
import { Model, Logger } from '../model/Model';
import { Service } from '../services/Service';
import { SensorObject } from '../data/object/SensorObject';
import { ListSourceNode } from '../nodes/sources/ListSourceNode';
import { Node } from '../graph/Node';
import { NodeData } from '../services/NodeData';
import { NodeDataService } from '../services/NodeDataService';
import { AxisRotation, ReferenceSpace } from '../data/space/ReferenceSpace';
import { Euler } from '../math/Euler';
import { Matrix4 } from '../math/Matrix4';
import { AngleUnit } from '../units/AngleUnit';
import { SensorValue } from '../data/values/SensorValue';
import { Accuracy } from '../data/values/Accuracy';
import { UnitValue } from '../units/UnitValue';

export { Trajectory } from './Trajectory';
export { BuilderGraph, Edge } from './graph';
export { ModelSerializer } from './ModelSerializer';
export type { ModelDeserializationOptions, SerializedModel, SerializedNode } from './ModelSerializer';
export { MissingFunctionError } from './MissingFunctionError';

/** Options of upstream's merge nodes: `maxCount` is the number of contributors that completes a group. */
export interface MergeShapeOptions extends MergeOptions {
    /** Contributors that complete a group (upstream's name of {@link MergeOptions.expected}). */
    maxCount?: number;
}

/**
 * Upstream's frame merge: `mergeFn` says which frames belong together (frames with the same
 * key are merged), `groupFn` names the contributor slot.
 *
 * @deprecated use {@link MergeNode} (`.merge(keyFn, { objectFilter })` in a GraphBuilder); this keeps
 * upstream's `(mergeFn, groupFn, { timeout, timeoutUnit, minCount, maxCount })` signature.
 * @example
 * ```ts
 * new FrameMergeNode((frame) => frame.source.uid, (frame, options) => options.sourceNode, { timeout: 100, minCount: 1 });
 * ```
 */
export class FrameMergeNode<In extends DataFrame = DataFrame> extends MergeNode<In> {
    constructor(
        protected mergeFn: (frame: In) => unknown,
        groupFn: (frame: In, options: PushOptions) => unknown = (_f, o) => o.sourceNode,
        options: MergeShapeOptions = {},
    ) {
        if (typeof mergeFn !== 'function') {
            throw new InvalidValueError('FrameMergeNode needs a merge key function (frame) => key as its first argument');
        }
        const { maxCount, ...rest } = options;
        super(groupFn, { timeoutUnit: TimeUnit.MILLISECOND, ...rest, expected: rest.expected ?? maxCount });
    }

    /** One group per merge key; a frame whose key is `undefined` or `null` passes on unchanged. */
    protected groupKeys(frame: In): string[] {
        const key = this.mergeFn(frame);
        return key === undefined || key === null ? [] : [`g:${String(key)}`];
    }
}

/** @deprecated use {@link FrameMergeNode} (upstream's name of the merge shape's base class). */
export const MergeShape = FrameMergeNode;
/** @deprecated use {@link FrameMergeNode} (upstream's name of the merge shape's base class). */
export type MergeShape<In extends DataFrame = DataFrame> = FrameMergeNode<In>;

/**
 * Merges the frames that hold objects with the same uid: the objects that `options.objectFilter`
 * selects (one merge per selected uid), else the frames' source objects; `groupFn` names the
 * contributor slot.
 *
 * @deprecated use {@link MergeNode} with an `objectFilter` (`(o, frame) => o === frame.source` for the source).
 */
export class ObjectMergeNode<In extends DataFrame = DataFrame> extends FrameMergeNode<In> {
    constructor(groupFn: (frame: In, options: PushOptions) => unknown = (_f, o) => o.sourceNode, options: MergeShapeOptions = {}) {
        super((frame) => frame.source?.uid, groupFn, options);
    }

    /** With an `objectFilter`, one group per selected object's uid (MergeNode's own grouping); else the source's uid. */
    protected groupKeys(frame: In): string[] {
        return this.options.objectFilter ? MergeNode.prototype['groupKeys'].call(this, frame) : super.groupKeys(frame);
    }
}

/**
 * Merges the frames whose source objects have the same uid, one slot per pushing node.
 *
 * @deprecated use {@link MergeNode} with `objectFilter: (o, frame) => o === frame.source`.
 */
export class SourceMergeNode<In extends DataFrame = DataFrame> extends FrameMergeNode<In> {
    constructor(timeout = 100, timeoutUnit: TimeUnit = TimeUnit.MILLISECOND, options: MergeShapeOptions = {}) {
        super(
            (frame) => frame.source?.uid,
            (_f, o) => o.sourceNode,
            { timeout, timeoutUnit, ...options },
        );
    }
}

/** @deprecated use {@link CloneNode}. */
export const FrameCloneNode = CloneNode;
/** @deprecated use {@link CloneNode}. */
export type FrameCloneNode<In extends DataFrame = DataFrame> = CloneNode<In>;

/** @deprecated use {@link DelayNode}. */
export const FrameDelayNode = DelayNode;
/** @deprecated use {@link DelayNode}. */
export type FrameDelayNode<In extends DataFrame = DataFrame> = DelayNode<In>;

/** @deprecated use {@link PropertyFilterNode} (a selector and a modifier instead of upstream's abstract `processValue`). */
export const PropertyFilterProcessingNode = PropertyFilterNode;
/** @deprecated use {@link PropertyFilterNode}. */
export type PropertyFilterProcessingNode<S = any, In extends DataFrame = DataFrame> = PropertyFilterNode<S, In>;

/**
 * The angular velocity of an object relative to a reference object.
 *
 * @deprecated use {@link RelativeVelocity} (a {@link Velocity} holds both linear and angular parts).
 */
@SerializableObject({ name: 'RelativeAngularVelocity' })
export class RelativeAngularVelocity extends RelativePosition<AngularVelocity> {
    @SerializableMember({ type: AngularVelocity })
    public referenceValue: AngularVelocity;

    constructor(referenceObjectUID = '', value: AngularVelocity = new AngularVelocity()) {
        super(referenceObjectUID);
        this.referenceValue = value;
    }
}

/**
 * The linear velocity of an object relative to a reference object.
 *
 * @deprecated use {@link RelativeVelocity} (a {@link Velocity} holds both linear and angular parts).
 */
@SerializableObject({ name: 'RelativeLinearVelocity' })
export class RelativeLinearVelocity extends RelativePosition<LinearVelocity> {
    @SerializableMember({ type: LinearVelocity })
    public referenceValue: LinearVelocity;

    constructor(referenceObjectUID = '', value: LinearVelocity = new LinearVelocity()) {
        super(referenceObjectUID);
        this.referenceValue = value;
    }
}

/**
 * Upstream's in-memory query evaluator.
 *
 * @deprecated use {@link matchesQuery}.
 */
export const MemoryQueryEvaluator = {
    /** @deprecated use {@link matchesQuery}. */
    evaluate<T>(object: T, query: FilterQuery<T> | FilterQuery): boolean {
        return matchesQuery(object, query as FilterQuery);
    },
};

const UUID_PATTERN = /^[0-9a-f]{8}-[0-9a-f]{4}-[1-8][0-9a-f]{3}-[89ab][0-9a-f]{3}-[0-9a-f]{12}$/i;

/**
 * A UUID value (upstream's class).
 *
 * @deprecated use {@link generateUUID}; uids are plain strings here.
 * @example
 * ```ts
 * UUID.fromString('not a uuid'); // undefined
 * UUID.generate().toString();    // a random version 4 UUID
 * ```
 */
export class UUID {
    private constructor(private readonly value: string) {}

    /** A new random (version 4) UUID. */
    public static generate(): UUID {
        return new UUID(generateUUID());
    }

    /** The UUID a string spells (RFC 4122 form), or `undefined` when it is not one. */
    public static fromString(text: string): UUID | undefined {
        return typeof text === 'string' && UUID_PATTERN.test(text) ? new UUID(text.toLowerCase()) : undefined;
    }

    /** The canonical lower-case form. */
    public toString(): string {
        return this.value;
    }
}

/** @deprecated use {@link deepClone}. */
export const cloneDeep = deepClone;

/** Upstream's misspelling of {@link TemperatureUnit.CELSIUS}, as a read-only alias (`'celcius'` is an alias of the unit, see below). */
Object.defineProperty(TemperatureUnit, 'CELCIUS', {
    get: () => TemperatureUnit.CELSIUS,
    enumerable: false,
    configurable: true,
});

declare module '../units/TemperatureUnit' {
    // eslint-disable-next-line @typescript-eslint/no-namespace
    namespace TemperatureUnit {
        /** @deprecated use {@link TemperatureUnit.CELSIUS}. */
        const CELCIUS: TemperatureUnit;
    }
}

/** Upstream's name of {@link Unit.prefixes}. */
Object.defineProperty(Unit.prototype, 'prefixType', {
    get(this: Unit) {
        return this.prefixes;
    },
    enumerable: false,
    configurable: true,
});

declare module '../units/Unit' {
    interface Unit {
        /** @deprecated use {@link Unit.prefixes}. */
        readonly prefixType: string;
    }
}

/**
 * Upstream's global clock set-up: make the process default clock (what code outside any model
 * reads through `TimeService.now()`) a wall clock in `unit`, default milliseconds. Microseconds
 * use the optional `microtime` package, chosen explicitly here, never because it is installed.
 * A model still reads its own TimeService.
 *
 * @deprecated give the model its clock: `ModelBuilder.addService(new TimeService({ unit }))` or
 * `TimeService.microtime()`.
 * @returns the new default clock
 */
function initializeTimeService(unit: TimeUnit = TimeUnit.MILLISECOND): TimeService {
    if (!(unit instanceof TimeUnit)) throw new InvalidValueError(`TimeService.initialize takes a TimeUnit, got ${String(unit)}`);
    const service =
        unit === TimeUnit.MICROSECOND
            ? TimeService.microtime()
            : new TimeService({
                  unit,
                  clock: unit === TimeUnit.MILLISECOND ? () => Date.now() : () => TimeUnit.MILLISECOND.convert(Date.now(), unit),
              });
    TimeService.default = service;
    return service;
}
Object.defineProperty(TimeService, 'initialize', { value: initializeTimeService, writable: true, configurable: true, enumerable: false });

declare module '../services/TimeService' {
    // eslint-disable-next-line @typescript-eslint/no-namespace
    namespace TimeService {
        /** @deprecated give the model its clock: `addService(new TimeService({ unit }))`. */
        function initialize(unit?: TimeUnit): TimeService;
    }
}

/**
 * Upstream's function member: there, the function's source text was written into the document and
 * evaluated when it was read. Documents never carry code here (a document could run anything), so
 * a function member is not written, a document that has one is a DeserializationError, and a
 * deserialised object keeps the function its class gives it (a class field or the initializer).
 *
 * @deprecated keep functions in the class (fields or methods); documents carry data only.
 * @example
 * ```ts
 * @SerializableObject()
 * class Rule { @SerializableMemberFunction() test = (x: number) => x > 2; }
 * DataSerializer.deserialize(DataSerializer.serialize(new Rule())).test(3); // true: the class's own
 * ```
 */
export function SerializableMemberFunction(options: SerializableMemberOptions = {}): PropertyDecorator {
    return SerializableMember({ ...options, type: Function });
}

/** A deep copy through the serialised form, optionally as another registered type (upstream's `DataSerializer.clone`). */
function cloneThroughJSON<T, D = T>(value: T, type?: Constructor<D>): D {
    const json = DataSerializer.serialize(value);
    if (type && json && typeof json === 'object' && !Array.isArray(json)) {
        const name = DataSerializer.typeName(type);
        if (!name) throw new SerializationError(`Type ${type.name} is not registered as serialisable`);
        json.__type = name;
    }
    return DataSerializer.deserialize(json, type as any);
}

/** Upstream's static metadata look-ups on DataSerializer (kept here, outside the core bundle). */
export interface DataSerializerMetadataStatics {
    /** @deprecated use {@link DataSerializerUtils.getMetadata} */
    getMetadata(target: any): ObjectMetadata | undefined;
    /** @deprecated use {@link DataSerializerUtils.getRootMetadata} */
    getRootMetadata(target: any): ObjectMetadata | undefined;
    /** @deprecated use {@link DataSerializerUtils.getRootMetadata} */
    findRootMetaInfo(target: any): ObjectMetadata | undefined;
    /** A deep copy through the serialised form. */
    clone<T, D = T>(value: T, type?: Constructor<D>): D;
}

Object.assign(DataSerializer, {
    getMetadata: (target: any) => DataSerializerUtils.getMetadata(target),
    getRootMetadata: (target: any) => DataSerializerUtils.getRootMetadata(target),
    findRootMetaInfo: (target: any) => DataSerializerUtils.getRootMetadata(target),
    clone: cloneThroughJSON,
} as DataSerializerMetadataStatics);

declare module '../serialization/DataSerializer' {
    // eslint-disable-next-line @typescript-eslint/no-namespace
    namespace DataSerializer {
        /** @deprecated use {@link DataSerializerUtils.getMetadata} */
        function getMetadata(target: any): ObjectMetadata | undefined;
        /** @deprecated use {@link DataSerializerUtils.getRootMetadata} */
        function getRootMetadata(target: any): ObjectMetadata | undefined;
        /** @deprecated use {@link DataSerializerUtils.getRootMetadata} */
        function findRootMetaInfo(target: any): ObjectMetadata | undefined;
        /**
         * A deep copy made through the serialised form, optionally as another registered type
         * (a super or subclass: the members the two share are copied). In the browser, part of
         * the upstream add-on.
         */
        function clone<T, D = T>(value: T, type?: Constructor<D>): D;
    }
}

/**
 * Upstream's Proxy handler for data services (`new Proxy(service, new DataServiceProxy())`):
 * property reads go to the service, and its methods are bound to it, so the proxy behaves as the
 * service itself (uid, dataType, insert, findAll ...).
 *
 * @deprecated use the service itself; a WorkerNode gives its workers the model's services.
 */
export class DataServiceProxy<S extends object = any> implements ProxyHandler<S> {
    /** Read a property of the service; methods come bound to the service (classes, such as `dataType`, as they are). */
    public get(target: S, property: string | symbol): any {
        const value = Reflect.get(target, property, target);
        return typeof value === 'function' && value.prototype === undefined ? value.bind(target) : value;
    }
}

declare module '../data/object/DataObject' {
    interface DataObject {
        /**
         * The relative positions (upstream's field; read-only here).
         * @deprecated use `getRelativePositions()`, `addRelativePosition()`, `removeRelativePositions()`
         */
        readonly relativePositions: RelativePosition[];
    }
}

Object.defineProperty(DataObject.prototype, 'relativePositions', {
    configurable: true,
    get(this: DataObject): RelativePosition[] {
        return this.getRelativePositions();
    },
});

// ---- upstream data, serialisation, position, math and unit compatibility (issue #21, helper upA) ----

// Upstream's spelling 'celcius' names the Celsius scale: an alias within the temperature base
// name, so `Unit.findByName('celcius')` and `new Unit('celcius', { baseName: 'temperature' })`
// (upstream's own declaration of it) are TemperatureUnit.CELSIUS. A re-creation without
// definitions only adds the aliases.
new TemperatureUnit('celsius', { baseName: 'temperature', aliases: ['celcius', 'degree celcius', 'degrees celcius'] });

declare module '../services/NodeDataService' {
    interface NodeDataService {
        /** The state a node keeps about an object, given the object itself (upstream 1.x's form). */
        findData<T = any>(nodeUID: string, object: DataObject | string): Promise<T | undefined>;
        /** Store the state a node keeps about an object, given the object itself (upstream 1.x's form). */
        insertData<T = any>(nodeUID: string, object: DataObject | string, data: T): Promise<T>;
        /** Remove a node's state about an object, given the object itself (upstream 1.x's form). */
        deleteData(nodeUID: string, object?: DataObject | string): Promise<void>;
    }
}

// upstream passes the object itself where NodeDataService takes its uid
for (const method of ['findData', 'insertData', 'deleteData'] as const) {
    const core = NodeDataService.prototype[method] as (this: NodeDataService, ...args: any[]) => any;
    (NodeDataService.prototype as any)[method] = function (this: NodeDataService, nodeUID: string, object: unknown, ...rest: unknown[]) {
        return core.call(this, nodeUID, object instanceof DataObject ? object.uid : object, ...rest);
    };
}

declare module '../data/space/ReferenceSpace' {
    interface ReferenceSpace {
        /**
         * Load the parent chain again from a data service (each parent by `parentUID`, up to a
         * space without one), so that changes stored to a parent since this space was made apply
         * to its transformations. Resolves with this space.
         *
         * @example
         * ```ts
         * await room.update(model.findDataService(ReferenceSpace));
         * ```
         * @throws InvalidValueError when a parent is not in the service or the chain is cyclic
         */
        update(service: { findByUID(uid: string): Promise<DataObject | undefined> }): Promise<this>;
    }
}

const EULER_ORDERS = ['XYZ', 'YZX', 'ZXY', 'XZY', 'YXZ', 'ZYX'];

/** Whether a value is a `{ x, y, z, order?, unit? }` with finite angles, a valid order and an AngleUnit. */
function isAxisRotation(v: any): v is AxisRotation {
    return (
        v !== null &&
        typeof v === 'object' &&
        [v.x, v.y, v.z].every(Number.isFinite) &&
        Object.keys(v).every((k) => ['x', 'y', 'z', 'order', 'unit'].includes(k)) &&
        (v.order === undefined || EULER_ORDERS.includes(v.order)) &&
        (v.unit === undefined || v.unit instanceof AngleUnit)
    );
}

// ReferenceSpace.rotation({ x, y, z, order?, unit? }) and perspective(left, right, bottom, top,
// near, far): upstream's forms (declared on the class, implemented here).
const spaceRotation = ReferenceSpace.prototype.rotation as (this: ReferenceSpace, ...args: any[]) => ReferenceSpace;
ReferenceSpace.prototype.rotation = function (this: ReferenceSpace, a: any, ...rest: any[]) {
    if (isAxisRotation(a)) return spaceRotation.call(this, new Euler(a.x, a.y, a.z, a.order ?? 'XYZ', a.unit ?? AngleUnit.RADIAN));
    return spaceRotation.call(this, a, ...rest);
} as any;

const spacePerspective = ReferenceSpace.prototype.perspective as (this: ReferenceSpace, ...args: any[]) => ReferenceSpace;
ReferenceSpace.prototype.perspective = function (this: ReferenceSpace, m: any, ...planes: number[]) {
    if (typeof m !== 'number') return spacePerspective.call(this, m);
    const [right, bottom, top, near, far] = planes;
    const all = [m, ...planes];
    if (all.length !== 6 || !all.every(Number.isFinite) || m === right || bottom === top) {
        throw new InvalidValueError(`Invalid perspective frustum (${all.join(', ')})`);
    }
    if (!(near > 0 && far > near)) throw new InvalidValueError(`A perspective needs 0 < near < far, not near ${near} and far ${far}`);
    return spacePerspective.call(this, new Matrix4().makePerspective(m, right, top, bottom, near, far));
} as any;

ReferenceSpace.prototype.update = async function <T extends ReferenceSpace>(
    this: T,
    service: { findByUID(uid: string): Promise<DataObject | undefined> },
): Promise<T> {
    const seen = new Set<string>([this.uid]);
    // eslint-disable-next-line @typescript-eslint/no-this-alias
    let space: ReferenceSpace = this;
    while (space.parentUID !== undefined) {
        const uid = space.parentUID;
        if (seen.has(uid)) throw new InvalidValueError(`Reference space ${this.uid} has a cyclic parent chain (at ${uid})`);
        seen.add(uid);
        const parent = await service.findByUID(uid).catch(() => undefined);
        if (!(parent instanceof ReferenceSpace))
            throw new InvalidValueError(`Parent reference space ${uid} of ${space.uid} is not in the service`);
        space.parent = parent;
        space = parent;
    }
    return this;
};

declare module '../data/object/DataObject' {
    interface DataObject {
        /**
         * A deep copy as an instance of another DataObject class (a subclass or a superclass, e.g.
         * a plain object turned into a sensor object), with this object's data and, for members
         * this object does not have, the type's defaults.
         * @throws InvalidValueError when `type` is not a DataObject class
         */
        clone<T extends DataObject>(type: new () => T): T;
        /** A deep copy with the same uid. */
        clone(): this;
    }
}

const objectClone = DataObject.prototype.clone;
DataObject.prototype.clone = function (this: DataObject, type?: new () => DataObject) {
    const copy = (objectClone as () => DataObject).call(this);
    if (type === undefined) return copy;
    if (typeof type !== 'function' || !(type.prototype instanceof DataObject || type === DataObject)) {
        throw new InvalidValueError(`DataObject.clone(type) needs a DataObject class, got ${(type as any)?.name ?? String(type)}`);
    }
    return Object.assign(new type(), copy);
} as typeof objectClone;

// Upstream sensor values carry an accuracy: `velocity.setAccuracy(new Accuracy2D(1, 1, unit))`.
declare module '../data/values/SensorValue' {
    interface SensorValue {
        /** How accurate the reading is (e.g. an `Accuracy1D` in the value's unit); none by default. */
        accuracy?: Accuracy;
        /**
         * Set the accuracy of the reading; returns this for chaining.
         * @example
         * ```ts
         * LinearVelocity.fromArray([1, 0, 0]).setAccuracy(new Accuracy1D(0.05, LinearVelocityUnit.METER_PER_SECOND));
         * ```
         */
        setAccuracy(accuracy: Accuracy | undefined): this;
    }
}

SensorValue.prototype.setAccuracy = function <T extends SensorValue>(this: T, accuracy: Accuracy | undefined): T {
    this.accuracy = accuracy;
    return this;
};
DataSerializer.registerType(SensorValue, { name: 'SensorValue', members: { x: Number, y: Number, z: Number, accuracy: Accuracy } });

// A number with a unit (upstream serialises UnitValue).
DataSerializer.registerType(UnitValue, { name: 'UnitValue', members: { value: Number, unit: Unit } });

// ---- upstream node and model patterns (upB: nodes, shapes, services) ----

/**
 * Upstream's `frame.getSensor(Type, ...args)`: with construction arguments, a sensor the frame
 * does not have is created with them and added. Without arguments it is the core's look-up.
 */
const coreGetSensor = DataFrame.prototype.getSensor;
DataFrame.prototype.getSensor = function getSensor<T extends SensorObject>(
    this: DataFrame,
    type: new (...args: any[]) => T,
    ...args: any[]
): T | undefined {
    const found = coreGetSensor.call(this, type) as T | undefined;
    if (found !== undefined || args.length === 0) return found;
    const sensor = new type(...args);
    this.addSensor(sensor);
    return sensor;
};

declare module '../data/DataFrame' {
    interface DataFrame {
        /**
         * The first sensor of a class, or, given construction arguments, a new one added to the frame
         * when it has none (upstream's form).
         * @deprecated add sensors explicitly: `frame.getSensor(T) ?? frame.addSensor(new T(...))`
         */
        getSensor<T extends SensorObject>(type: new (...args: any[]) => T, ...args: any[]): T | undefined;
    }
}

/**
 * Upstream stops a model by emitting its `destroy` event (`model.emit('destroy')`,
 * `this.graph.emitAsync('destroy')` from a node): timers stop, and the pushes and pulls in progress
 * finish. Here that event is the notice that {@link Model.destroy} sends, so emitting it on a
 * model that is not destroyed yet destroys the model once no push or pull is in progress
 * (`emitAsync` resolves then).
 */
const coreEmit = Model.prototype.emit;
const coreEmitAsync = Model.prototype.emitAsync;
function destroyWhenIdle(model: Model): Promise<void> {
    return model.whenIdle().then(() => model.destroy());
}
Model.prototype.emit = function emit(this: Model, event: string | symbol, ...args: any[]): boolean {
    if (event === 'destroy' && !this.isDestroyed) {
        destroyWhenIdle(this).catch((e) => this.logger('error', `destroy failed: ${String(e)}`));
        return true;
    }
    return coreEmit.call(this, event, ...args);
};
Model.prototype.emitAsync = function emitAsync(this: Model, event: string | symbol, ...args: any[]): Promise<void> {
    if (event === 'destroy' && !this.isDestroyed) return destroyWhenIdle(this);
    return coreEmitAsync.call(this, event, ...args);
};

/**
 * Upstream's `frame.addReferenceSpace(space)`: the frame carries the space (as one of its objects),
 * so a `ReferenceSpaceConversionNode` given the space's uid finds it in the frame.
 */
function addReferenceSpace(this: DataFrame, space: ReferenceSpace): DataFrame {
    if (!(space instanceof ReferenceSpace)) throw new InvalidValueError(`addReferenceSpace needs a ReferenceSpace, got ${String(space)}`);
    return this.addObject(space);
}
Object.defineProperty(DataFrame.prototype, 'addReferenceSpace', { value: addReferenceSpace, writable: true, configurable: true });

declare module '../data/DataFrame' {
    interface DataFrame {
        /**
         * Carry a reference space in the frame (one of its objects).
         * @deprecated use `frame.addObject(space)`; a conversion node given the uid finds it there
         */
        addReferenceSpace(space: ReferenceSpace): DataFrame;
    }
}

/**
 * Upstream's `service.logger` (a driver's too): the model's logger, or a silent one before the
 * service joins a model. Assigning `service.logger = fn` gives that service its own.
 */
Object.defineProperty(Service.prototype, 'logger', {
    configurable: true,
    get(this: Service): Logger {
        return this.model?.logger ?? (() => undefined);
    },
    set(this: Service, logger: Logger) {
        Object.defineProperty(this, 'logger', { value: logger, writable: true, configurable: true, enumerable: true });
    },
});

declare module '../services/Service' {
    interface Service {
        /**
         * The model's logger (silent before the service joins a model).
         * @deprecated use `this.model?.logger`
         */
        logger: Logger;
    }
}

/** Upstream's name of a ListSourceNode's list of frames still to hand out (read and assigned). */
Object.defineProperty(ListSourceNode.prototype, 'inputData', {
    configurable: true,
    get(this: ListSourceNode) {
        return (this as any).frames;
    },
    set(this: ListSourceNode, frames: DataFrame[]) {
        if (!Array.isArray(frames))
            throw new InvalidValueError(`ListSourceNode.inputData must be an array of frames, got ${String(frames)}`);
        (this as any).frames = frames;
    },
});

declare module '../nodes/sources/ListSourceNode' {
    interface ListSourceNode<Out extends DataFrame = DataFrame> {
        /**
         * The frames still to hand out, oldest first.
         * @deprecated use `add(...frames)` and `size`
         */
        inputData: Out[];
    }
}

/** The model's NodeDataService of a node, or a ServiceNotFoundError naming the node. */
function nodeDataService(node: Node<any, any>): NodeDataService {
    const service = node.model?.findDataService(NodeData);
    if (!(service instanceof NodeDataService))
        throw new ServiceNotFoundError(`Node "${node.name}" needs a NodeDataService for its node data`);
    return service;
}

/** Upstream's `this.getNodeData(object, defaultData)`: this node's stored data about an object. */
function getNodeData<T>(this: Node<any, any>, object: DataObject | string, defaultData?: T): Promise<T | undefined> {
    const uid = typeof object === 'string' ? object : object.uid;
    return nodeDataService(this)
        .findData<T>(this.uid, uid)
        .then((data) => data ?? defaultData);
}

/** Upstream's `this.setNodeData(object, data)`: store this node's data about an object. */
function setNodeData<T>(this: Node<any, any>, object: DataObject | string, data: T): Promise<T> {
    return nodeDataService(this).insertData(this.uid, typeof object === 'string' ? object : object.uid, data);
}
Object.defineProperty(Node.prototype, 'getNodeData', { value: getNodeData, writable: true, configurable: true });
Object.defineProperty(Node.prototype, 'setNodeData', { value: setNodeData, writable: true, configurable: true });

declare module '../graph/Node' {
    // eslint-disable-next-line @typescript-eslint/no-unused-vars -- declaration merging needs Node's own type parameters
    interface Node<In, Out> {
        /**
         * This node's stored data about an object (`defaultData` when there is none).
         * @deprecated use `this.model.findDataService(NodeData).findData(this.uid, object.uid)`
         */
        getNodeData<T = any>(object: DataObject | string, defaultData?: T): Promise<T | undefined>;
        /**
         * Store this node's data about an object.
         * @deprecated use `this.model.findDataService(NodeData).insertData(this.uid, object.uid, data)`
         */
        setNodeData<T = any>(object: DataObject | string, data: T): Promise<T>;
    }
}

// ---- upstream's abstract remote transport layer (RemoteService and its nodes; helper upR) ----
export * from './remote';
export * from './remoteNodes';
export * from './distance';
export * from './ActuatorObject';
