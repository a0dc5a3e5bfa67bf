import { expect } from 'chai';
import { ActuatorObject, ActuatableObject, DataSerializer, InvalidValueError, DataObject } from '../../src';

describe('compat: ActuatorObject', () => {
    it('invokes a property with its arguments and resolves with its result', async () => {
        const calls: unknown[][] = [];
        const lamp = new ActuatorObject('lamp').addProperty('switch', async (...args: unknown[]) => {
            calls.push(args);
            return 'ok';
        });
        expect(await lamp.invoke('switch', true, 80)).to.equal('ok');
        expect(calls).to.deep.equal([[true, 80]]);
        expect(lamp.propertyNames).to.deep.equal(['switch']);
        expect(lamp).to.be.instanceOf(DataObject);
        expect(ActuatableObject).to.equal(ActuatorObject);
    });

    it('an unknown property, a bad name or a non-function are InvalidValueErrors naming them', async () => {
        const lamp = new ActuatorObject('lamp').addProperty('switch', () => 1);
        await expect(lamp.invoke('dim')).to.be.rejectedWith(
            InvalidValueError,
            'Actuator "lamp" has no property "dim" (its properties: "switch")',
        );
        expect(() => lamp.addProperty('', () => 1)).to.throw(InvalidValueError, /non-empty string/);
        expect(() => lamp.addProperty('x', 'run' as any)).to.throw(InvalidValueError, 'Actuator "lamp": property "x" needs a function');
        expect(lamp.removeProperty('switch')).to.equal(true);
        expect(lamp.removeProperty('switch')).to.equal(false);
        await expect(lamp.invoke('switch')).to.be.rejectedWith(InvalidValueError, /its properties: none/);
    });

    it('serialises the property names and never the functions; a read object needs its functions again', async () => {
        const lamp = new ActuatorObject('lamp').addProperty('switch', () => 'on').addProperty('dim', () => 'dimmed');
        const json = DataSerializer.serialize(lamp) as any;
        expect(json.__type).to.equal('ActuatorObject');
        expect(json.actuatorProperties).to.deep.equal(['switch', 'dim']);
        expect(JSON.stringify(json)).to.not.include('=>');
        const back = DataSerializer.deserialize<ActuatorObject>(json);
        expect(back).to.be.instanceOf(ActuatorObject);
        expect(back.propertyNames).to.deep.equal(['switch', 'dim']);
        await expect(back.invoke('switch')).to.be.rejectedWith(
            InvalidValueError,
            /has no function here .*addProperty\("switch", fn\) first/,
        );
        back.addProperty('switch', () => 'on again');
        expect(await back.invoke('switch')).to.equal('on again');
        expect(back.propertyNames).to.deep.equal(['switch', 'dim']);
    });
});
