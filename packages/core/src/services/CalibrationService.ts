import { DataService } from './DataService';
import { DataServiceDriver } from './DataServiceDriver';
import { MemoryDataService } from './MemoryDataService';
import { SerializableMember, SerializableObject } from '../serialization/decorators';
import { TimeService } from './TimeService';
import type { DataObject } from '../data/object/DataObject';
import type { DataFrame } from '../data/DataFrame';
import { InvalidValueError } from '../utils/errors';

/** A stored calibration: what the offline stage learnt, for the online stage to use. */
@SerializableObject({ name: 'CalibrationData' })
export class CalibrationData<T = any> {
    /** The calibration's key, e.g. `"camera-1/space"`. */
    @SerializableMember({ type: String })
    public uid: string;
    /** When it was made, in the TimeService unit. */
    @SerializableMember({ type: Number })
    public timestamp: number;
    /** Number of samples it was fitted on. */
    @SerializableMember({ type: Number })
    public samples: number;
    /** The calibration itself (any serialisable value: numbers, a ReferenceSpace, ...). */
    @SerializableMember({ type: Object })
    public data: T;

    constructor(uid = '', data?: T, samples = 0, timestamp = TimeService.now()) {
        this.uid = uid;
        this.data = data as T;
        this.samples = samples;
        this.timestamp = timestamp;
    }
}

/**
 * Keeps calibrations between the offline stage (training, calibrating) and the online stage
 * (tracking), and between runs when given a persistent driver.
 *
 * @example
 * ```ts
 * ModelBuilder.create().addService(new CalibrationService(new SQLiteDataServiceDriver(CalibrationData, { file })))
 * ```
 */
export class CalibrationService extends DataService<string, CalibrationData> {
    constructor(driver?: DataServiceDriver<string, CalibrationData>) {
        super(driver ?? new MemoryDataService<string, CalibrationData>(CalibrationData));
    }

    /** Store a calibration under a key. */
    public store<T>(key: string, data: T, samples = 0): Promise<CalibrationData<T>> {
        const time = this.model?.timeService.now() ?? TimeService.now();
        return this.insert(key, new CalibrationData(key, data, samples, time)) as Promise<CalibrationData<T>>;
    }

    /** The calibration stored under a key, if any. */
    public async load<T>(key: string): Promise<T | undefined> {
        return (await this.findByUID(key))?.data as T | undefined;
    }

    private _callback?: (object: DataObject, frame: DataFrame) => void;
    private _suspended = false;

    /**
     * Start a calibration run: from now on the model's CalibrationNodes that use this service hold
     * back every frame (it goes no further) and give each of its objects to `callback`, until
     * {@link stop}. Use it for a procedure that needs the raw data for a while (hold the phone
     * still, walk to the marks) before normal processing resumes.
     *
     * @example
     * ```ts
     * service.start((object) => samples.push(object.position));
     * await walkTheCalibrationPath();
     * service.stop();
     * ```
     * @throws {InvalidValueError} When `callback` is not a function
     */
    public start(callback: (object: DataObject, frame: DataFrame) => void): void {
        if (typeof callback !== 'function')
            throw new InvalidValueError('CalibrationService.start needs a callback (object, frame) => void');
        this._callback = callback;
        this._suspended = false;
    }

    /** Keep holding frames back but stop calling the callback, until {@link resume}. */
    public suspend(): void {
        this._suspended = true;
    }

    /** Call the callback again after {@link suspend}. */
    public resume(): void {
        this._suspended = false;
    }

    /** End the calibration run: frames pass through the CalibrationNodes again. */
    public stop(): void {
        this._callback = undefined;
        this._suspended = false;
    }

    /** Whether a calibration run is going on (started and not stopped; suspended included). */
    public get calibrating(): boolean {
        return this._callback !== undefined;
    }

    /** @internal a CalibrationNode's frame: true when the running calibration holds it back. */
    public intercept(frame: DataFrame): boolean {
        const callback = this._callback;
        if (!callback) return false;
        if (!this._suspended) for (const object of frame.getObjects()) callback(object, frame);
        return true;
    }
}
