import { expect } from 'chai';
import * as https from 'https';
import { AddressInfo } from 'net';
import * as mqtt from 'mqtt';
import { DataObject, DataObjectService, MemoryDataService, VirtualTimeService } from '@openhps/core';
import { MQTTClient, PROTOCOL_VERSION, RemoteContext, RemoteError, RemoteService, SocketClient, SocketServer } from '../src';
import { startMosquitto, MosquittoBroker, needMosquitto } from '../../../test/services';
import { makeCertificates, passwordFile } from './tls';

const quiet = () => undefined;
/**
 * The certificates of the Mosquitto suite, made once per process: openssl takes 1 to 2 s for their
 * four keys on a busy machine, and Stryker runs the suite's `before` again for every mutant.
 */
let suiteCertificates: ReturnType<typeof makeCertificates> | undefined;

/** The ACL of docs/remote.md (prefix `openhps`), with the read grants of this test's two endpoints. */
export const ACL = `# every user publishes only under its own name (the sender level is its user name)
pattern write openhps/+/push/%u
pattern write openhps/+/pull/%u
pattern write openhps/+/event/%u
pattern write openhps/+/service/%u
pattern write openhps/+/response/+/%u
# and reads the responses addressed to it
pattern read openhps/+/response/%u/+

# the model that exposes the service "objects": it reads the calls of it
user server
topic read openhps/objects/service/+

# the model that calls it: it reads the service's events, from server only
user phone
topic read openhps/objects/event/server
`;

describe('remote over Mosquitto with passwords, an ACL and TLS', function () {
    this.timeout(60000);
    let broker: MosquittoBroker;
    let certs: ReturnType<typeof makeCertificates>;
    const links: MQTTClient[] = [];
    const link = (user: string, password: string, extra: Record<string, unknown> = {}) => {
        const l = new MQTTClient({
            url: `mqtts://127.0.0.1:${broker.ports.tls}`,
            tls: { ca: certs.ca },
            id: user,
            username: user,
            password,
            reconnectPeriod: 0,
            connectTimeout: 5000,
            logger: quiet,
            ...extra,
        });
        links.push(l);
        return l;
    };

    before(async function () {
        needMosquitto(this);
        this.timeout(120000);
        certs = suiteCertificates ??= makeCertificates(['phone', 'mallory']);
        broker = await startMosquitto({
            allowAnonymous: false,
            files: {
                passwd: passwordFile({ server: 'server-pw', phone: 'phone-pw', mallory: 'mallory-pw' }),
                acl: ACL,
                'ca.crt': certs.ca,
                'server.crt': certs.cert,
                'server.key': certs.key,
            },
            ports: ['tls', 'mtls'],
            config: (b) => [
                `password_file ${b.file('passwd')}`,
                `acl_file ${b.file('acl')}`,
                `listener ${b.ports.tls} 127.0.0.1`,
                `cafile ${b.file('ca.crt')}`,
                `certfile ${b.file('server.crt')}`,
                `keyfile ${b.file('server.key')}`,
                // client certificates: the certificate's common name is the user name the ACL sees
                `listener ${b.ports.mtls} 127.0.0.1`,
                `cafile ${b.file('ca.crt')}`,
                `certfile ${b.file('server.crt')}`,
                `keyfile ${b.file('server.key')}`,
                'require_certificate true',
                'use_identity_as_username true',
            ],
            log: quiet,
        });
    });

    after(async () => {
        for (const l of links) await l.close();
        await broker?.stop();
    });

    it('refuses wrong credentials and an unknown CA over TLS; the right ones connect', async () => {
        await expect(link('phone', 'wrong').connect()).to.be.rejectedWith(
            RemoteError,
            /Cannot connect to the MQTT broker at mqtts:\/\/127\.0\.0\.1:\d+: .*(Not authorized|Bad username or password)/,
        );
        await expect(link('nobody', 'x').connect()).to.be.rejectedWith(RemoteError, /Not authorized|Bad username or password/);
        const untrusting = link('phone', 'phone-pw', { tls: {} });
        await expect(untrusting.connect()).to.be.rejectedWith(RemoteError, /self.signed|unable to verify|certificate/i);
        const anonymous = await mqtt.connectAsync(broker.url, { reconnectPeriod: 0 }).then(
            (c) => c.endAsync().then(() => 'connected'),
            (e: Error) => e.message,
        );
        expect(anonymous).to.match(/Not authorized|Bad username or password/);
        await link('phone', 'phone-pw').connect();
    });

    it('with the ACL a broker user reads nothing of the layout, cannot impersonate an endpoint or forge its responses; the real call resolves', async () => {
        const local = new DataObjectService(new MemoryDataService(DataObject));
        await local.insert('tag', new DataObject('tag', 'a tag'));
        const contexts: Omit<RemoteContext, 'endpoint'>[] = [];
        const server = link('server', 'server-pw', {
            authorize: ({ endpoint, ...ctx }: RemoteContext) => {
                contexts.push(ctx);
                return ctx.sender !== 'mallory';
            },
        });
        await server.exposeService(local, { name: 'objects', allowWrites: true });
        const phone = link('phone', 'phone-pw');
        const objects = new RemoteService<DataObject>(phone, 'objects', { endpoint: 'server' });
        expect(await objects.count()).to.equal(1);

        const mallory = await mqtt.connectAsync(`mqtts://127.0.0.1:${broker.ports.tls}`, {
            ca: certs.ca,
            username: 'mallory',
            password: 'mallory-pw',
            clientId: 'mallory',
            reconnectPeriod: 0,
        });
        try {
            // Mosquitto 2.0 grants the subscription but delivers nothing without a read grant
            const seen: string[] = [];
            mallory.on('message', (topic) => seen.push(topic));
            await mallory.subscribeAsync(['openhps/#'], { qos: 1 });
            expect(await objects.count()).to.equal(1); // a request and a response mallory must not see
            // impersonating phone, and forging a response of server: the broker drops both (write ACL)
            const call = (from: string, id: string, method = 'deleteAll') =>
                JSON.stringify({ v: PROTOCOL_VERSION, kind: 'service', uid: 'objects', from, id, method, args: [] });
            await mallory.publishAsync('openhps/objects/service/phone', call('phone', 'imp-1'), { qos: 1 });
            const forged = {
                v: PROTOCOL_VERSION,
                kind: 'response',
                uid: 'objects',
                from: 'server',
                to: 'phone',
                id: 'x',
                ok: true,
                result: 99,
            };
            await mallory.publishAsync('openhps/objects/response/phone/server', JSON.stringify(forged), { qos: 1 });
            // under her own name she gets through, proven as mallory, and the hook refuses her; the
            // refusal is the one message she may read, and it comes after everything published before it
            const answer = new Promise<any>((r) => mallory.on('message', (_t, p) => r(JSON.parse(p.toString()))));
            await mallory.publishAsync('openhps/objects/service/mallory', call('mallory', 'own-1'), { qos: 1 });
            expect(await answer).to.deep.include({ id: 'own-1', ok: false });
            expect(seen).to.deep.equal(['openhps/objects/response/mallory/server']);
            expect(server.stats.droppedBy.unauthorized).to.equal(1);
            expect(contexts.map((c) => `${c.sender}:${c.method}`)).to.deep.equal(['phone:count', 'phone:count', 'mallory:deleteAll']);
            expect(contexts.every((c) => c.proven)).to.equal(true);
            expect(phone.stats.lateResponses).to.equal(0); // the forged response never reached phone
            expect(await local.count()).to.equal(1);
            expect(await objects.count()).to.equal(1);
        } finally {
            await mallory.endAsync();
        }
    });
    it("with client certificates the common name is the identity: phone is served, mallory's certificate cannot speak as phone", async () => {
        const local = new DataObjectService(new MemoryDataService(DataObject));
        await local.insert('tag', new DataObject('tag', 'a tag'));
        const server = link('server', 'server-pw', { authorize: (ctx: RemoteContext) => ctx.sender === 'phone' });
        await server.exposeService(local, { name: 'objects' });
        const time = new VirtualTimeService(); // acknowledgement timeouts on virtual time: no waiting
        const byCertificate = (cn: string, id: string) => {
            const l = new MQTTClient({
                timeService: time,
                url: `mqtts://127.0.0.1:${broker.ports.mtls}`,
                tls: { ca: certs.ca, cert: certs.clients[cn].cert, key: certs.clients[cn].key },
                id,
                reconnectPeriod: 0,
                connectTimeout: 5000,
                requestTimeout: 1500,
                ackTimeout: 500,
                logger: quiet,
            });
            links.push(l);
            return l;
        };
        expect(await new RemoteService(byCertificate('phone', 'phone'), 'objects', { endpoint: 'server' }).count()).to.equal(1);
        // mallory's certificate with the endpoint id phone: the broker drops the request (write ACL)
        // and does not deliver responses for phone to her (read ACL): the call times out
        const mallory = byCertificate('mallory', 'phone');
        await mallory.connect();
        const call = new RemoteService(mallory, 'objects', { endpoint: 'server' }).count();
        call.catch(() => undefined); // asserted below
        await time.advance(1500); // re-sent at 500 and 1000 ms, rejected at the 1500 ms deadline
        await expect(call).to.be.rejectedWith(RemoteError, /No acknowledgement of service .* within 1500 ms/);
        expect(mallory.stats.retries).to.equal(2);
        // no certificate at all: refused by the listener
        const none = new MQTTClient({
            url: `mqtts://127.0.0.1:${broker.ports.mtls}`,
            tls: { ca: certs.ca },
            reconnectPeriod: 0,
            connectTimeout: 3000,
            logger: quiet,
        });
        links.push(none);
        await expect(none.connect()).to.be.rejectedWith(RemoteError, /Cannot connect/);
    });
});

describe('remote over socket.io on HTTPS', function () {
    this.timeout(60000);

    it('a SocketClient trusts the CA it is given and calls the service; without it the connection fails', async () => {
        const certs = makeCertificates();
        const server = https.createServer({ cert: certs.cert, key: certs.key });
        await new Promise<void>((r) => server.listen(0, '127.0.0.1', () => r()));
        const url = `https://127.0.0.1:${(server.address() as AddressInfo).port}`;
        const endpoint = new SocketServer({ server, id: 'server', auth: 'tls-token', logger: quiet });
        const local = new DataObjectService(new MemoryDataService(DataObject));
        await local.insert('tag', new DataObject('tag', 'a tag'));
        await endpoint.exposeService(local, { name: 'objects' });
        const good = new SocketClient({ url, token: 'tls-token', id: 'phone', tls: { ca: certs.ca }, logger: quiet });
        const bad = new SocketClient({ url, token: 'tls-token', id: 'other', reconnection: false, logger: quiet });
        try {
            expect(await new RemoteService(good, 'objects').count()).to.equal(1);
            await expect(bad.connect()).to.be.rejectedWith(RemoteError, /self.signed|unable to verify|certificate|websocket error/i);
        } finally {
            await bad.close();
            await good.close();
            await endpoint.close();
            await new Promise((r) => server.close(r));
        }
    });
});
