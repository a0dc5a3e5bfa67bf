// The public API of @openhps/remote, listed by name: a new export is added here on purpose.
// Internals (marked internal in their doc comments) are left out, as they are of the declarations.
export { MAX_IDENTIFIER_LENGTH, PROTOCOL_VERSION, identifierProblem, validateMessage } from './protocol';
export type { MessageKind, RemoteMessage, WireError } from './protocol';
export {
    RemoteAuthError,
    RemoteBusyError,
    RemoteClosedError,
    RemoteError,
    RemoteForbiddenError,
    RemoteIdentifierError,
    RemoteOptionError,
    RemoteTimeoutError,
} from './errors';
export { decodeValue, encodeValue, fromWireError, toWireError } from './values';
export { DEFAULT_SERVICE_METHODS, RemoteEndpoint } from './RemoteEndpoint';
export { assertIdentifier } from './endpointTypes';
export type {
    DropReason,
    ExposeServiceOptions,
    MessageOrigin,
    MessageTopic,
    RemoteAuthorizer,
    RemoteContext,
    RemoteEndpointOptions,
    RemoteNodeHandler,
    RemoteStats,
} from './endpointTypes';
export { RemoteNode, RemoteSinkNode, RemoteSourceNode } from './RemoteNode';
export type { RemoteNodeOptions, RemoteSourceNodeOptions } from './RemoteNode';
export { RemoteService } from './RemoteService';
export type { RemoteServiceOptions } from './RemoteService';
export { MQTTClient } from './mqtt/MQTTClient';
export type { MQTTClientOptions } from './mqtt/MQTTClient';
export { EmbeddedBroker } from './mqtt/EmbeddedBroker';
export type { EmbeddedBrokerOptions } from './mqtt/EmbeddedBroker';
export { SOCKET_EVENT, SocketServer } from './socket/SocketServer';
export type { SocketServerOptions } from './socket/SocketServer';
export { SocketClient } from './socket/SocketClient';
export type { SocketClientOptions } from './socket/SocketClient';
export { READ_SERVICE_METHODS, WRITE_SERVICE_METHODS } from './RemoteEndpoint';
