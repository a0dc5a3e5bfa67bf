import { SerializableArrayMember, SerializableObject } from '../serialization/decorators';
import { DataObject } from '../data/object/DataObject';
import { InvalidValueError } from '../utils/errors';

/** What an actuator property does when invoked: any arguments, any (awaited) result. */
export type ActuatorCallback = (...args: any[]) => unknown;

/**
 * A data object that can be acted on (upstream's `ActuatorObject`): a light, a lock, a robot's
 * motor, each state change a named property with the function that performs it.
 *
 * The names are serialised, the functions never are (documents never carry code): an actuator
 * read from a document, a data service or another process knows its property names, and needs
 * {@link addProperty} again before those can be invoked.
 *
 * @example
 * ```ts
 * const lamp = new ActuatorObject('lamp')
 *   .addProperty('switch', async (on: boolean) => hue.setState({ on }));
 * await lamp.invoke('switch', true);
 * lamp.propertyNames; // ['switch']
 * ```
 */
@SerializableObject({ name: 'ActuatorObject' })
export class ActuatorObject extends DataObject {
    /** The names of the properties, serialised. */
    @SerializableArrayMember(String)
    protected actuatorProperties: string[] = [];
    private callbacks?: Map<string, ActuatorCallback>;

    /** The names of the object's actuator properties. */
    public get propertyNames(): string[] {
        return this.actuatorProperties.slice();
    }

    /**
     * Add (or replace) a property and the function that performs it; returns this.
     * @throws {InvalidValueError} for a name that is not a non-empty string, or a callback that is not a function
     */
    public addProperty(name: string, callback: ActuatorCallback): this {
        if (typeof name !== 'string' || name === '')
            throw new InvalidValueError(`Actuator "${this.uid}": a property name must be a non-empty string`);
        if (typeof callback !== 'function') throw new InvalidValueError(`Actuator "${this.uid}": property "${name}" needs a function`);
        if (!this.actuatorProperties.includes(name)) this.actuatorProperties.push(name);
        (this.callbacks ??= new Map()).set(name, callback);
        return this;
    }

    /** Remove a property; returns whether it existed. */
    public removeProperty(name: string): boolean {
        const i = this.actuatorProperties.indexOf(name);
        if (i < 0) return false;
        this.actuatorProperties.splice(i, 1);
        this.callbacks?.delete(name);
        return true;
    }

    /**
     * Perform a property with the arguments given (upstream passed them as one array); resolves
     * with its result. Rejects with an InvalidValueError for an unknown property, and for a known
     * one whose function is not here (the object was read from a document): upstream resolved
     * `undefined` for both, which looked like success.
     */
    public async invoke(name: string, ...args: unknown[]): Promise<unknown> {
        if (!this.actuatorProperties.includes(name)) {
            const known = this.actuatorProperties.map((n) => `"${n}"`).join(', ') || 'none';
            throw new InvalidValueError(`Actuator "${this.uid}" has no property "${String(name)}" (its properties: ${known})`);
        }
        const callback = this.callbacks?.get(name);
        if (!callback) {
            throw new InvalidValueError(
                `Actuator "${this.uid}": property "${name}" has no function here (functions are not serialised): addProperty("${name}", fn) first`,
            );
        }
        return callback(...args);
    }
}

/** @deprecated use {@link ActuatorObject} (upstream's other name of it). */
export const ActuatableObject = ActuatorObject;
/** @deprecated use {@link ActuatorObject}. */
export type ActuatableObject = ActuatorObject;
