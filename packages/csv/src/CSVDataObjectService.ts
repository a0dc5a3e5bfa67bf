import { DataObject, DataObjectService, DataServiceDriver, InvalidValueError } from '@openhps/core';
import { CSVError } from './CSVError';
import { CSVReader } from './CSVReader';
import type { CSVReaderOptions, CSVRow, CSVRowInfo } from './CSVReaderOptions';

/**
 * Turns a row into the object(s) to store. Return `undefined` (or `null`) to store nothing for
 * the row. Throwing (or rejecting) makes the row malformed.
 */
export type CSVObjectCallback<T extends DataObject> = (
    row: CSVRow,
    info: CSVRowInfo,
) => T | T[] | undefined | null | Promise<T | T[] | undefined | null>;

/** Options of a {@link CSVDataObjectService}. */
export interface CSVDataObjectServiceOptions<T extends DataObject = DataObject> extends CSVReaderOptions {
    /**
     * The storage driver. Default: in memory, for `DataObject` (so the service replaces the
     * model's default DataObjectService and `model.findDataService(DataObject)` finds it). Give a
     * driver for a subclass (`new MemoryDataService(Beacon)`) to keep the loaded objects apart.
     */
    driver?: DataServiceDriver<string, T>;
    /**
     * What a malformed row does: it is always reported as a {@link CSVError} (an `error` event on
     * the service, or the model's logger when nobody listens); then `'skip'` loads the other
     * rows, `'stop'` fails the model build with the error. Default `'skip'`.
     */
    onError?: 'skip' | 'stop';
}

/**
 * A data service that loads objects from a CSV file when the model is built (beacons, landmarks,
 * access points with their positions), one callback per row. It is a {@link DataObjectService},
 * so nodes find it like any other: `model.findDataService(DataObject)` with the default driver
 * (it then replaces the model's default service), or `findDataService(Beacon)` with a driver for
 * a subclass. Objects pushed through the model later are stored in it as usual.
 *
 * @example
 * ```ts
 * // beacons.csv:  Beacon,X,Y   (metres)
 * const beacons = new CSVDataObjectService('beacons.csv', (row) => {
 *     const beacon = new DataObject(row.Beacon);
 *     beacon.setPosition(new Absolute2DPosition(row.X, row.Y, LengthUnit.METER));
 *     return beacon;
 * }, { types: { X: 'number', Y: 'number' } });
 *
 * const model = await ModelBuilder.create().addService(beacons).from().to().build();
 * await model.findDataService(DataObject).findByUID('A'); // beacon A, with its position
 * ```
 */
export class CSVDataObjectService<T extends DataObject = DataObject> extends DataObjectService<T> {
    /** The file, as given. */
    public readonly file: string;
    protected rowCallback: CSVObjectCallback<T>;
    protected reader: CSVReader;
    protected onError: 'skip' | 'stop';
    private _loaded = 0;

    /**
     * @param file path of the CSV file; it must exist when the model is built
     * @param rowCallback turns a row into the object(s) to store
     * @param options reading options, the driver and the error policy
     * @throws InvalidValueError for invalid options
     */
    constructor(file: string, rowCallback: CSVObjectCallback<T>, options: CSVDataObjectServiceOptions<T> = {}) {
        super(options.driver);
        if (typeof rowCallback !== 'function')
            throw new InvalidValueError(`CSVDataObjectService "${file}": the row callback must be a function`);
        if (options.onError !== undefined && options.onError !== 'skip' && options.onError !== 'stop') {
            throw new InvalidValueError(`CSVDataObjectService "${file}": onError must be 'skip' or 'stop', got ${String(options.onError)}`);
        }
        this.file = file;
        this.rowCallback = rowCallback;
        this.onError = options.onError ?? 'skip';
        this.reader = new CSVReader(file, options);
        // DataService builds its driver on `build`; the objects can only be stored after that,
        // and `emitAsync` runs listeners in parallel, so build the driver and then load, in one listener.
        this.removeAllListeners('build');
        this.on('build', async () => {
            await this.driver.emitAsync('build');
            await this.load();
        });
    }

    /** Number of objects stored by the last {@link load}. */
    public get loadedCount(): number {
        return this._loaded;
    }

    /**
     * Read the file and store its objects (done when the model is built; call it again to
     * reload: objects are stored by uid, so rows replace the stored versions).
     * @returns the number of objects stored
     * @throws CSVError when the file cannot be read, or for a malformed row with `onError: 'stop'`
     */
    public async load(): Promise<number> {
        await this.reader.check();
        this.reader.reset();
        let count = 0;
        try {
            for (let result = await this.reader.next(); result !== undefined; result = await this.reader.next()) {
                if (result.error) {
                    if (result.fatal || this.onError === 'stop') throw result.error;
                    this._report(result.error);
                    continue;
                }
                let out: T | T[] | undefined | null;
                try {
                    out = await this.rowCallback(result.row, result.info);
                    for (const object of out === undefined || out === null ? [] : Array.isArray(out) ? out : [out]) {
                        if (!(object instanceof DataObject)) {
                            throw new CSVError(
                                `the row callback returned ${String(object)} instead of a DataObject`,
                                this.file,
                                result.info.line,
                                { code: 'CSV_ROW' },
                            );
                        }
                        await this.insert(object.uid, object);
                        count++;
                    }
                } catch (e) {
                    const error =
                        e instanceof CSVError
                            ? e
                            : new CSVError(`the row callback failed: ${(e as Error)?.message ?? e}`, this.file, result.info.line, {
                                  code: 'CSV_ROW',
                                  cause: e,
                              });
                    if (this.onError === 'stop') throw error;
                    this._report(error);
                }
            }
        } finally {
            this.reader.close();
        }
        this._loaded = count;
        return count;
    }

    private _report(error: CSVError): void {
        if (this.listenerCount('error') > 0) this.emit('error', error);
        else if (this.model) this.model.logger('warn', error.message, error);
    }
}
