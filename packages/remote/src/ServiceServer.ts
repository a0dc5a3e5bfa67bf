import { Service, ServiceExposure } from '@openhps/core';
import type { RemoteMessage } from './protocol';
import type { ExposeServiceOptions, RemoteAuthorizer, RequestHost } from './endpointTypes';
import type { DedupWindow } from './Deduplication';
import { decodeValue, encodeValue, toWireError } from './values';

interface Exposed {
    exposure: ServiceExposure;
    authorize?: RemoteAuthorizer;
    detach: () => void;
}

/**
 * The services an endpoint exposes and the calls it answers for them: only the methods core's
 * `ServiceExposure` allows (read-only unless writes are allowed), arguments decoded with the
 * checks of a trust boundary, each answer remembered so that a duplicate is not run twice, and
 * the services' events forwarded to remote listeners.
 * @internal
 */
export class ServiceServer {
    private services = new Map<string, Exposed>();

    /**
     * @param host the endpoint
     * @param dedup the endpoint's de-duplication window
     */
    constructor(
        private host: RequestHost,
        private dedup: DedupWindow,
    ) {}

    /**
     * Expose a service under `name` (replacing what was exposed under it).
     * @param sendEvent sends an event of the service to remote listeners
     */
    public expose(
        name: string,
        service: Service,
        options: ExposeServiceOptions,
        sendEvent: (event: string, args: unknown[]) => void,
    ): void {
        const events = options.events ?? ['insert', 'delete'];
        const exposure = new ServiceExposure(
            service,
            { methods: options.methods, allowWrites: options.allowWrites, caller: 'remotely' },
            name,
        );
        const offs = events.map((event) => exposure.on(event, (...args: unknown[]) => sendEvent(event, args.map(encodeValue))));
        const detach = () => {
            for (const off of offs) off();
        };
        this.services.get(name)?.detach();
        this.services.set(name, { exposure, authorize: options.authorize, detach });
    }

    /** Whether a service is exposed under `name`. */
    public has(name: string): boolean {
        return this.services.has(name);
    }

    /** The `authorize` hook of the service exposed under `name`. */
    public authorizer(name: string): RemoteAuthorizer | undefined {
        return this.services.get(name)?.authorize;
    }

    /** Stop forwarding events and forget every service (the endpoint closes). */
    public clear(): void {
        for (const e of this.services.values()) e.detach();
        this.services.clear();
    }

    /**
     * Answer a service call.
     * @returns the answer when the call ran here
     */
    public handle(msg: RemoteMessage): Promise<unknown> | undefined {
        const host = this.host;
        const exposed = this.services.get(msg.uid);
        if (!exposed) {
            host.drop('unknown-service', `call of ${msg.method} on service ${msg.uid}`);
            return;
        }
        const requestKey = `${msg.from}/${msg.id}`;
        const seen = this.dedup.answer(requestKey);
        if (seen) {
            host.respond(msg, seen);
            return undefined;
        }
        const refused = exposed.exposure.refusal(msg.method);
        if (refused) {
            host.drop('forbidden-method', `${msg.method} of service ${msg.uid}`);
            host.respond(msg, Promise.resolve({ ok: false, error: { name: 'RemoteForbiddenError', message: refused } }));
            return;
        }
        let args: unknown[];
        try {
            args = msg.args!.map((a, i) => decodeValue(a, `$.args[${i}]`));
        } catch (e) {
            host.drop('deserialize', `arguments of ${msg.method} on service ${msg.uid}: ${(e as Error).message}`);
            host.respond(msg, Promise.resolve({ ok: false, error: { name: 'DeserializationError', message: (e as Error).message } }));
            return;
        }
        const answer = Promise.resolve()
            .then(() => exposed.exposure.call(msg.method!, args))
            .then(
                (result) => ({ ok: true, result: encodeValue(result) }),
                (e) => ({ ok: false, error: toWireError(e) }),
            );
        this.dedup.rememberAnswer(requestKey, answer);
        host.respond(msg, answer, requestKey);
        return answer;
    }
}
