import type { RemoteMessage } from './protocol';
import type { MessageOrigin, RemoteAuthorizer, RemoteContext, RequestHost } from './endpointTypes';
import type { RemoteEndpoint } from './RemoteEndpoint';
import type { DedupWindow } from './Deduplication';
import type { NodeServer } from './NodeServer';
import type { ServiceServer } from './ServiceServer';

/**
 * The door of an endpoint for incoming pushes, pulls and service calls: at most `maxInFlight`
 * run at once (more are answered with a RemoteBusyError and not remembered), and each request to
 * a known node or service is decided by the service's `authorize` hook, then the endpoint's, with
 * what the transport proved about the sender. Duplicates of handled requests and requests for
 * unknown uids go straight to their server, which answers or drops them. A duplicate of a request
 * whose hooks are still deciding is ignored: the decision answers the request (a re-send later
 * finds it handled, or is decided again after a refusal), never a busy answer for one that runs.
 * @internal
 */
export class RequestGate {
    /** Incoming requests running now (those being decided included). */
    public inFlight = 0;
    /** Requests (sender/id) whose hooks are deciding. */
    private deciding = new Set<string>();

    /**
     * @param endpoint the endpoint (its options, id and state; given to the hooks)
     * @param host how to drop, answer and log
     * @param dedup the de-duplication window
     * @param nodes the node server
     * @param services the service server
     */
    constructor(
        private endpoint: RemoteEndpoint,
        private host: RequestHost & { log(level: 'error', message: string): void },
        private dedup: DedupWindow,
        private nodes: NodeServer,
        private services: ServiceServer,
    ) {}

    /** Authorise a request (service hook, then endpoint hook), then run it; refusals are answered. */
    public admit(msg: RemoteMessage, origin?: MessageOrigin): void {
        const { endpoint, host } = this;
        const options = endpoint.endpointOptions;
        const serviceHook = msg.kind === 'service' ? this.services.authorizer(msg.uid) : undefined;
        const hooks = [serviceHook, options.authorize].filter((h): h is RemoteAuthorizer => h !== undefined);
        const known = msg.kind === 'service' ? this.services.has(msg.uid) : this.nodes.nodes.has(msg.uid);
        const key = `${msg.from}/${msg.id}`;
        const seen = this.dedup.seen(key);
        const run = () => (msg.kind === 'service' ? this.services.handle(msg) : this.nodes.handle(msg));
        if (!known || seen) return void run();
        if (this.deciding.has(key)) return; // a re-send while its hooks decide: the decision answers it
        if (this.inFlight >= options.maxInFlight) {
            const message = `${this.inFlight} requests are running at ${endpoint.id} (maxInFlight ${options.maxInFlight}): ${msg.kind} ${msg.id} not run`;
            host.drop('busy', message);
            host.respond(msg, Promise.resolve({ ok: false, error: { name: 'RemoteBusyError', message } }));
            return;
        }
        this.inFlight++;
        const release = () => void this.inFlight--;
        if (hooks.length === 0) {
            const work = run();
            if (work) work.then(release, release);
            else release();
            return;
        }
        const context: RemoteContext = {
            endpoint,
            sender: msg.from,
            proven: origin !== undefined,
            ...(origin?.identity !== undefined ? { identity: origin.identity } : {}),
            kind: msg.kind,
            uid: msg.uid,
            ...(msg.method !== undefined ? { method: msg.method } : {}),
        };
        const decide = async (): Promise<boolean> => {
            for (const hook of hooks) if ((await hook(context, msg)) !== true) return false;
            return true;
        };
        this.deciding.add(key);
        decide().then(
            (ok) => {
                this.deciding.delete(key);
                if (endpoint.isClosed) return release();
                if (ok) {
                    const work = run();
                    if (work) work.then(release, release);
                    else release();
                    return;
                }
                release();
                this.refuse(
                    msg,
                    `${msg.kind === 'service' ? `Calling ${msg.method} of service` : `A ${msg.kind} of node`} ${msg.uid} is not authorised for ${msg.from}`,
                );
            },
            (e) => {
                this.deciding.delete(key);
                release();
                host.log('error', `@openhps/remote ${endpoint.id}: the authorize hook failed: ${(e as Error)?.message ?? String(e)}`);
                this.refuse(msg, `The authorisation of ${msg.kind} ${msg.id} failed`);
            },
        );
    }

    /** Answer a refused request with a RemoteForbiddenError and count it. */
    private refuse(msg: RemoteMessage, message: string): void {
        const host = this.host;
        host.drop('unauthorized', message);
        host.respond(msg, Promise.resolve({ ok: false, error: { name: 'RemoteForbiddenError', message } }));
    }
}
