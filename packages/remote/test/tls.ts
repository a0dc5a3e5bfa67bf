import { execFileSync } from 'child_process';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';

/**
 * A CA and a server certificate for 127.0.0.1/localhost, made with openssl in a temporary
 * directory; and a client certificate (`clients`) for each common name given.
 */
export function makeCertificates(clientNames: string[] = []): {
    ca: string;
    cert: string;
    key: string;
    clients: Record<string, { cert: string; key: string }>;
} {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-tls-'));
    const run = (...args: string[]) => execFileSync('openssl', args, { cwd: dir, stdio: 'pipe' });
    try {
        run(
            'req',
            '-x509',
            '-newkey',
            'rsa:2048',
            '-nodes',
            '-keyout',
            'ca.key',
            '-out',
            'ca.crt',
            '-days',
            '2',
            '-subj',
            '/CN=OpenHPS test CA',
        );
        run('req', '-newkey', 'rsa:2048', '-nodes', '-keyout', 'server.key', '-out', 'server.csr', '-subj', '/CN=localhost');
        fs.writeFileSync(path.join(dir, 'san.ext'), 'subjectAltName=IP:127.0.0.1,DNS:localhost\n');
        run(
            'x509',
            '-req',
            '-in',
            'server.csr',
            '-CA',
            'ca.crt',
            '-CAkey',
            'ca.key',
            '-CAcreateserial',
            '-out',
            'server.crt',
            '-days',
            '2',
            '-extfile',
            'san.ext',
        );
        const read = (f: string) => fs.readFileSync(path.join(dir, f), 'utf8');
        const clients: Record<string, { cert: string; key: string }> = {};
        for (const [i, cn] of clientNames.entries()) {
            run('req', '-newkey', 'rsa:2048', '-nodes', '-keyout', `c${i}.key`, '-out', `c${i}.csr`, '-subj', `/CN=${cn}`);
            run(
                'x509',
                '-req',
                '-in',
                `c${i}.csr`,
                '-CA',
                'ca.crt',
                '-CAkey',
                'ca.key',
                '-CAcreateserial',
                '-out',
                `c${i}.crt`,
                '-days',
                '2',
            );
            clients[cn] = { cert: read(`c${i}.crt`), key: read(`c${i}.key`) };
        }
        return { ca: read('ca.crt'), cert: read('server.crt'), key: read('server.key'), clients };
    } finally {
        fs.rmSync(dir, { recursive: true, force: true });
    }
}

/** A Mosquitto password file (mosquitto_passwd) for these users. */
export function passwordFile(users: Record<string, string>): string {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-passwd-'));
    const file = path.join(dir, 'passwd');
    try {
        fs.writeFileSync(file, '');
        for (const [user, pw] of Object.entries(users)) execFileSync('mosquitto_passwd', ['-b', file, user, pw], { stdio: 'pipe' });
        return fs.readFileSync(file, 'utf8');
    } finally {
        fs.rmSync(dir, { recursive: true, force: true });
    }
}

/**
 * The Mosquitto ACL of docs/remote.md for one remote node `uid` under `prefix`: every user
 * publishes only under its own name and reads the responses addressed to it; `consumer` reads the
 * node's pushes and events, `producer` its events.
 */
export function producerConsumerAcl(prefix: string, uid: string): string {
    return [
        `pattern write ${prefix}/+/push/%u`,
        `pattern write ${prefix}/+/event/%u`,
        `pattern write ${prefix}/+/response/+/%u`,
        `pattern read ${prefix}/+/response/%u/+`,
        'user consumer',
        `topic read ${prefix}/${uid}/push/+`,
        `topic read ${prefix}/${uid}/event/+`,
        'user producer',
        `topic read ${prefix}/${uid}/event/+`,
    ].join('\n');
}
