import { InvalidValueError } from '../../utils/errors';

/** The key under which a change-logged object gives its {@link ChangeLog}: `object[CHANGELOG_METADATA_KEY]`. */
export const CHANGELOG_METADATA_KEY: unique symbol = Symbol.for('openhps.changelog') as any;

/** One change of a property: its value before the first change and its latest value. */
export interface Change {
    /** The property, as a dotted path for changes inside a nested object (`'position.x'`). */
    property: string;
    oldValue: unknown;
    newValue: unknown;
}

/**
 * The changes made to an object (and the objects it holds) through its change-logged view,
 * merged per property: several writes to one property are one change from the first old value to
 * the latest new value, and a change back to the original value is no change at all.
 *
 * @example
 * ```ts
 * const o = createChangeLog(new DataObject('phone', 'Maxim'));
 * o.displayName = 'Beat';
 * o.displayName = 'Maxim';
 * getChangeLog(o)!.getLatestChanges(); // [] (back to the original)
 * ```
 */
export class ChangeLog {
    private _old = new Map<string, unknown>();
    private _new = new Map<string, unknown>();

    /** @internal record a write */
    public record(property: string, oldValue: unknown, newValue: unknown): void {
        if (!this._old.has(property)) this._old.set(property, oldValue);
        this._new.set(property, newValue);
    }

    /** The net changes since the log was created (or last reset), in the order first changed. */
    public getLatestChanges(): Change[] {
        const out: Change[] = [];
        for (const [property, oldValue] of this._old) {
            const newValue = this._new.get(property);
            if (!Object.is(oldValue, newValue)) out.push({ property, oldValue, newValue });
        }
        return out;
    }

    /** The changes that removed a value (it was defined and is now `undefined` or deleted). */
    public getDeletedProperties(): Change[] {
        return this.getLatestChanges().filter((c) => c.oldValue !== undefined && c.newValue === undefined);
    }

    /** The changes that gave a value to a property that had none. */
    public getAddedProperties(): Change[] {
        return this.getLatestChanges().filter((c) => c.oldValue === undefined && c.newValue !== undefined);
    }

    /** Forget the changes (e.g. after saving the object). */
    public reset(): void {
        this._old.clear();
        this._new.clear();
    }
}

const targets = new WeakMap<object, object>(); // view -> object
const views = new WeakMap<object, object>(); // object -> its view (one per object)

/** Objects whose internal slots a Proxy cannot reach are returned as they are (their inner changes are not logged). */
function loggable(v: unknown): v is object {
    if (v === null || typeof v !== 'object') return false;
    return !(
        v instanceof Map ||
        v instanceof Set ||
        v instanceof WeakMap ||
        v instanceof WeakSet ||
        v instanceof Date ||
        v instanceof RegExp ||
        v instanceof Promise ||
        v instanceof ArrayBuffer ||
        ArrayBuffer.isView(v)
    );
}

function unwrap<T>(v: T): T {
    return (v !== null && typeof v === 'object' && (targets.get(v as object) as T)) || v;
}

function view<T extends object>(object: T, parent?: { log: ChangeLog; path: string }[]): T {
    const existing = views.get(object);
    if (existing) return existing as T;
    const log = new ChangeLog();
    const record = (property: string, oldValue: unknown, newValue: unknown) => {
        log.record(property, oldValue, newValue);
        for (const p of parent ?? []) p.log.record(`${p.path}.${property}`, oldValue, newValue);
    };
    const proxy: T = new Proxy(object, {
        get(target, key) {
            if (key === CHANGELOG_METADATA_KEY) return log;
            // accessors run on the object itself, so a write is logged under the name it was made
            // with (`position`, not the `_position` behind it)
            const value = unwrap(Reflect.get(target, key, target));
            if (typeof key !== 'string' || !loggable(value)) return value;
            const ancestors = [{ log, path: key }, ...(parent ?? []).map((p) => ({ log: p.log, path: `${p.path}.${key}` }))];
            return view(value, ancestors);
        },
        set(target, key, value) {
            const newValue = unwrap(value);
            if (typeof key !== 'string') return Reflect.set(target, key, newValue, target);
            const oldValue = unwrap(Reflect.get(target, key, target));
            const ok = Reflect.set(target, key, newValue, target);
            if (ok && !Object.is(oldValue, newValue)) record(key, oldValue, newValue);
            return ok;
        },
        deleteProperty(target, key) {
            const had = typeof key === 'string' && Object.prototype.hasOwnProperty.call(target, key);
            const oldValue = had ? (target as any)[key] : undefined;
            const ok = Reflect.deleteProperty(target, key);
            if (ok && had && oldValue !== undefined) record(key as string, oldValue, undefined);
            return ok;
        },
    });
    targets.set(proxy, object);
    views.set(object, proxy);
    return proxy;
}

/**
 * A change-logged view of an object: the same object (same class, same values, serialisable as
 * before), whose writes through the view, also to nested objects and arrays, are recorded in a
 * {@link ChangeLog} (`getChangeLog(view)` or `view[CHANGELOG_METADATA_KEY]`). Writes straight to
 * the original object are not seen, nor changes inside Maps, Sets and Dates. One object has one
 * view: calling this again returns the same view and log.
 *
 * @example
 * ```ts
 * const phone = createChangeLog(object);
 * phone.position!.accuracy = 2;
 * getChangeLog(phone)!.getLatestChanges(); // [{ property: 'position.accuracy', ... }, ...]
 * ```
 * @throws {InvalidValueError} When `object` is not an object
 */
export function createChangeLog<T extends object>(object: T): T {
    if (object === null || typeof object !== 'object') {
        throw new InvalidValueError(`createChangeLog needs an object, got ${object === null ? 'null' : typeof object}`);
    }
    return view(unwrap(object));
}

/** The change log of a change-logged view, or `undefined` for any other value. */
export function getChangeLog(object: unknown): ChangeLog | undefined {
    if (object === null || typeof object !== 'object') return undefined;
    const log = (object as any)[CHANGELOG_METADATA_KEY];
    return log instanceof ChangeLog ? log : undefined;
}
