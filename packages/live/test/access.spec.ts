import { expect } from 'chai';
import type { IncomingMessage } from 'http';
import { AccessControl, LiveConfigError, LiveServer, TOKEN_COOKIE, isLoopback } from '../src';

/** A request as AccessControl sees it: its headers only. */
const req = (headers: Record<string, string>) => ({ headers }) as unknown as IncomingMessage;
const url = (path = '/') => new URL(path, 'http://127.0.0.1:8080');

/** A loopback control bound to port 8080, with the token given. */
function loopback(token?: string): AccessControl {
    const a = new AccessControl('127.0.0.1', token);
    a.bound(8080);
    return a;
}

describe('AccessControl (the rules of the live view, without a server)', () => {
    it('isLoopback: localhost, ::1 and all of 127.0.0.0/8, nothing that only starts or ends like them', () => {
        for (const host of ['localhost', '::1', '127.0.0.1', '127.10.200.3', '127.0.10.1', '127.0.0.10']) expect(isLoopback(host), host).to.equal(true);
        for (const host of ['', '127.0.0.1.evil.example', 'x127.0.0.1', '127.0.0', '0.0.0.0', '::', '10.0.0.1', 'localhost.example'])
            expect(isLoopback(host), host).to.equal(false);
    });

    it('a token is a string of 8 to 256 printable characters without spaces', () => {
        expect(new AccessControl('127.0.0.1', '12345678').token).to.equal('12345678');
        expect(new AccessControl('127.0.0.1', 'x'.repeat(256)).token).to.have.length(256);
        for (const bad of ['1234567', 'abcd efgh', ' abcdefgh', 'abcdefgh ', 'abcdefgh\n', 'x'.repeat(257), 123456789 as unknown as string]) {
            expect(() => new AccessControl('127.0.0.1', bad), JSON.stringify(bad)).to.throw(
                LiveConfigError,
                'the token must be 8 to 256 printable characters without spaces',
            );
        }
        // true: a random one of 24 bytes, base64url
        expect(new AccessControl('127.0.0.1', true).token).to.match(/^[A-Za-z0-9_-]{32}$/);
    });

    it('beyond loopback a token is required, and the host must be an IP address (or every interface)', () => {
        for (const host of ['0.0.0.0', '::', '10.0.0.1', '192.168.1.5', 'fe80::1']) {
            expect(() => new AccessControl(host, undefined), host).to.throw(LiveConfigError, `binding the live view to ${host} exposes the model`);
            expect(new AccessControl(host, 'a-secret-token').token, host).to.equal('a-secret-token');
        }
        expect(() => new AccessControl('example.com', 'a-secret-token')).to.throw(LiveConfigError, 'host must be an IP address or localhost, not "example.com"');
        // loopback needs neither
        expect(new AccessControl('localhost', undefined).token).to.equal(undefined);
        expect(new AccessControl('::1', undefined).token).to.equal(undefined);
    });

    it('on loopback only the three names of this server on its port are a Host; a foreign one is quoted in 64 characters', () => {
        const a = loopback();
        for (const host of ['127.0.0.1:8080', 'localhost:8080', '[::1]:8080']) expect(a.refuse(req({ host }), url()), host).to.equal(undefined);
        expect(a.refuse(req({ host: '127.0.0.1:8081' }), url())).to.equal('Host "127.0.0.1:8081" is not this server (use http://127.0.0.1:PORT/)');
        expect(a.refuse(req({}), url())).to.equal('Host "" is not this server (use http://127.0.0.1:PORT/)');
        const long = `${'a'.repeat(100)}.example`;
        expect(a.refuse(req({ host: long }), url())).to.equal(`Host "${'a'.repeat(64)}" is not this server (use http://127.0.0.1:PORT/)`);
        // beyond loopback any Host is taken (the token guards it)
        const open = new AccessControl('0.0.0.0', 'a-secret-token');
        expect(open.refuse(req({ host: 'anything:1', authorization: 'Bearer a-secret-token' }), url())).to.equal(undefined);
    });

    it('an Origin must be the server itself; a foreign one is quoted in 64 characters', () => {
        const a = loopback();
        expect(a.refuse(req({ host: '127.0.0.1:8080', origin: 'http://127.0.0.1:8080' }), url())).to.equal(undefined);
        expect(a.refuse(req({ host: '127.0.0.1:8080', origin: 'http://localhost:8080' }), url())).to.equal(
            'a page of another origin (http://localhost:8080) may not connect',
        );
        const evil = `http://${'e'.repeat(80)}.example`;
        expect(a.refuse(req({ host: '127.0.0.1:8080', origin: evil }), url())).to.equal(`a page of another origin (${evil.slice(0, 64)}) may not connect`);
    });

    it('the token comes from ?token=, a Bearer header or the cookie, in that order', () => {
        const a = loopback('a-secret-token');
        const token = (headers: Record<string, string>, path?: string) => a.requestToken(req(headers), url(path));
        expect(token({}, '/?token=q-token')).to.equal('q-token');
        expect(token({ authorization: 'Bearer b-token', cookie: `${TOKEN_COOKIE}=c-token` }, '/?token=q-token')).to.equal('q-token');
        expect(token({ authorization: 'Bearer b-token', cookie: `${TOKEN_COOKIE}=c-token` })).to.equal('b-token');
        expect(token({ authorization: 'Basic b-token', cookie: `${TOKEN_COOKIE}=c-token` })).to.equal('c-token');
        // the cookie among others, decoded, with "=" in its value
        expect(token({ cookie: `other=1; ${TOKEN_COOKIE}=c%20t=k; last=2` })).to.equal('c t=k');
        expect(token({ cookie: `${TOKEN_COOKIE}x=no; other=${TOKEN_COOKIE}` })).to.equal(undefined);
        expect(token({})).to.equal(undefined);
    });

    it('tokenMatches: without a token anything passes; with one, only it, and nothing longer than 256 characters is hashed', () => {
        expect(loopback().tokenMatches(undefined)).to.equal(true);
        expect(loopback().tokenMatches('whatever')).to.equal(true);
        const a = loopback('a-secret-token');
        expect(a.tokenMatches('a-secret-token')).to.equal(true);
        for (const bad of ['a-secret-toke', 'a-secret-token ', undefined, 42, ['a-secret-token']]) expect(a.tokenMatches(bad), String(bad)).to.equal(false);
        const longest = 'x'.repeat(256);
        expect(loopback(longest).tokenMatches(longest)).to.equal(true);
        expect(loopback(longest).tokenMatches(`${longest}x`)).to.equal(false);
    });

    it('refuse: with a token, a request without it or with a wrong one is refused, the right one from any source passes', () => {
        const a = loopback('a-secret-token');
        const host = '127.0.0.1:8080';
        const required = 'a token is required (open the URL the server printed, with its ?token=)';
        expect(a.refuse(req({ host }), url())).to.equal(required);
        expect(a.refuse(req({ host }), url('/?token=wrong-token'))).to.equal(required);
        expect(a.refuse(req({ host }), url('/?token=a-secret-token'))).to.equal(undefined);
        expect(a.refuse(req({ host, cookie: `${TOKEN_COOKIE}=a-secret-token` }), url())).to.equal(undefined);
        // the Host check comes first: the right token does not make a foreign Host right
        expect(a.refuse(req({ host: 'evil.example' }), url('/?token=a-secret-token'))).to.match(/^Host "evil.example"/);
    });
});

describe('LiveServer options (checked when it is made)', () => {
    it('the page limits are positive: a limit that would leave every page without updates is a LiveConfigError naming it', () => {
        for (const name of ['maxPages', 'window', 'pointsPerTrack', 'pointsPerUpdate', 'trailPoints']) {
            for (const bad of [0, -1, 1.5, NaN, '2']) {
                expect(() => new LiveServer({ [name]: bad } as any), `${name} ${bad}`).to.throw(
                    LiveConfigError,
                    `${name} must be a whole number of at least 1, not ${bad}`,
                );
            }
            expect(new LiveServer({ [name]: 1 }).options[name as 'window']).to.equal(1);
        }
        for (const name of ['stallTimeout', 'messageRate']) {
            for (const bad of [0, -5, NaN, Infinity, '30']) {
                expect(() => new LiveServer({ [name]: bad } as any), `${name} ${bad}`).to.throw(LiveConfigError, `${name} must be a finite number above 0, not ${bad}`);
            }
            expect(new LiveServer({ [name]: 0.5 }).options[name as 'stallTimeout']).to.equal(0.5);
        }
        expect(() => new LiveServer({ updateHz: 101 })).to.throw(LiveConfigError, 'updateHz must be from 0 (updates only on flush()) to 100, not 101');
    });
});
