import { expect } from 'chai';
import {
    ModelBuilder,
    DataObject,
    DataObjectService,
    MemoryDataService,
    DataServiceOptions,
    Logger,
} from '../../src';

/** A driver with a setting of its own, as upstream drivers read them from `this.options`. */
class SettingDriver<T> extends MemoryDataService<string, T> {
    constructor(dataType: new () => T, options?: DataServiceOptions) {
        super(dataType, options);
    }

    public get timeout(): number {
        return this.options.timeout ?? 200;
    }
}

describe('upstream 1.x service patterns (issue 21)', () => {
    it('a driver keeps the options it was made with (`this.options`, default {})', () => {
        expect(new SettingDriver(DataObject, { timeout: 50 }).timeout).to.equal(50);
        expect(new SettingDriver(DataObject).timeout).to.equal(200);
    });

    it("a service's driver gets the service's model at build, and both read the model's logger", async () => {
        const lines: string[] = [];
        const logger: Logger = (level, message) => void lines.push(`${level}:${message}`);
        const driver = new SettingDriver(DataObject);
        const service = new DataObjectService(driver);
        expect(driver.model).to.equal(undefined);
        expect(driver.logger('info', 'before')).to.equal(undefined); // silent before the model
        const model = await ModelBuilder.create().withLogger(logger).addService(service).from().to().build();
        expect(driver.model).to.equal(model);
        expect(service.logger).to.equal(logger);
        driver.logger('warn', 'from the driver');
        expect(lines).to.deep.equal(['warn:from the driver']);
        const own: Logger = () => undefined;
        driver.logger = own; // a service may have its own
        expect(driver.logger).to.equal(own);
        expect(service.logger).to.equal(logger);
        await model.destroy();
    });

    it('deleteAll emits `deleteAll` with its query once the values are deleted', async () => {
        const model = await ModelBuilder.create().from().to().build();
        const service = model.findDataService(DataObject)!;
        await service.insert('a', new DataObject('a', 'Beat'));
        await service.insert('b', new DataObject('b', 'Other'));
        const seen: unknown[] = [];
        service.on('deleteAll', (query: unknown) => void seen.push(query));
        await service.deleteAll({ displayName: 'Beat' });
        expect(seen).to.deep.equal([{ displayName: 'Beat' }]);
        expect(await service.count()).to.equal(1);
        await service.deleteAll();
        expect(seen).to.deep.equal([{ displayName: 'Beat' }, undefined]);
        expect(await service.count()).to.equal(0);
        await model.destroy();
    });
});
