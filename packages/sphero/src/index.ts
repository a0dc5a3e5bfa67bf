// The public API of @openhps/sphero, listed by name: a new export is added here on purpose.
// Internals (marked internal in their doc comments) are left out, as they are of the declarations.
export { SpheroError } from './protocol/SpheroError';
export { SpheroProtocolError } from './protocol/SpheroProtocolError';
export { SpheroChecksumError } from './protocol/SpheroChecksumError';
export { SpheroFlag } from './protocol/SpheroFlag';
export { SpheroErrorCode, spheroErrorName } from './protocol/SpheroErrorCode';
export { SpheroDeviceId } from './protocol/SpheroDeviceId';
export { SpheroTargetId } from './protocol/SpheroTargetId';
export { ApiCommandId, DriveCommandId, IOCommandId, PowerCommandId, SensorCommandId } from './protocol/SpheroCommandIds';
export { SpheroDriveFlag } from './protocol/SpheroDriveFlag';
export { SpheroLocatorFlag } from './protocol/SpheroLocatorFlag';
export { NOTIFICATION_SEQUENCE, SpheroPacket } from './protocol/SpheroPacket';
export type { SpheroPacketInit } from './protocol/SpheroPacket';
export { SpheroPacketCodec } from './protocol/SpheroPacketCodec';
export { SpheroPacketDecoder } from './protocol/SpheroPacketDecoder';
export type { SpheroDecoderOptions, SpheroDecoderProblem, SpheroDecoderStats } from './protocol/SpheroPacketDecoder';
export { SpheroCommand } from './protocol/SpheroCommand';
export { SpheroCollisionMethod, SpheroCommands, SpheroMiniLed } from './protocol/SpheroCommands';
export type { SpheroCollisionOptions } from './protocol/SpheroCommands';
export { SpheroExtendedSensorMask, SpheroSensorMask } from './protocol/SpheroSensorMask';
export type {
    SpheroAttitude,
    SpheroQuaternion,
    SpheroSensorGroup,
    SpheroSensorMasks,
    SpheroSensorSample,
    SpheroVector2,
    SpheroVector3,
} from './protocol/SpheroSensorSample';
export { SpheroSensorLayout } from './protocol/SpheroSensorLayout';
export type { SpheroSensorField } from './protocol/SpheroSensorLayout';
export { SpheroCollision } from './protocol/SpheroCollision';
export type { SpheroTransport } from './transport/SpheroTransport';
export { SpheroTransportClosedError } from './transport/SpheroTransportClosedError';
export { TransportUnavailableError } from './transport/TransportUnavailableError';
export type { TransportUnavailableReason } from './transport/TransportUnavailableError';
export { BaseSpheroTransport } from './transport/BaseSpheroTransport';
export { InProcessTransport } from './transport/InProcessTransport';
export type { InProcessDelivery, InProcessTransportOptions } from './transport/InProcessTransport';
export { SerialTransport } from './transport/SerialTransport';
export type { SerialBinding, SerialTransportOptions } from './transport/SerialTransport';
export { BleTransport, SPHERO_BLE_HANDSHAKE, SPHERO_BLE_UUIDS } from './transport/BleTransport';
export type { BleTransportOptions, NobleCharacteristicLike, NobleLike, NoblePeripheralLike } from './transport/BleTransport';
export { SpheroTimeoutError } from './driver/SpheroTimeoutError';
export { SpheroResponseError } from './driver/SpheroResponseError';
export { SpheroHeading, spheroHeadingToYaw } from './driver/SpheroHeading';
export { SpheroDriver } from './driver/SpheroDriver';
export type {
    SpheroCollisionEvent,
    SpheroDriverOptions,
    SpheroDriverStats,
    SpheroNotificationEvent,
    SpheroRollOptions,
    SpheroSendOptions,
    SpheroSensorEvent,
    SpheroStreamingOptions,
    SpheroWarningEvent,
} from './driver/SpheroDriver';
export type { SpheroSensorStream } from './driver/SpheroSensorStream';
export { SeededRandom } from './simulator/SeededRandom';
export { SpheroMotionModel } from './simulator/SpheroMotionModel';
export type { SpheroMotionOptions, SpheroMotionStep } from './simulator/SpheroMotionModel';
export { SpheroOdometry } from './simulator/SpheroOdometry';
export type { SpheroDriftOptions } from './simulator/SpheroOdometry';
export { SpheroMiniSimulator } from './simulator/SpheroMiniSimulator';
export type {
    SpheroArena,
    SpheroGroundTruthSample,
    SpheroImuNoiseOptions,
    SpheroMiniSimulatorOptions,
    SpheroSimulatorStats,
} from './simulator/SpheroMiniSimulator';
export { SimulatedSerialBinding } from './simulator/SimulatedSerialBinding';
export type { SimulatedSerialBindingOptions } from './simulator/SimulatedSerialBinding';
export { SpheroDataObject } from './nodes/SpheroDataObject';
export { SpheroSensorSource } from './nodes/SpheroSensorSource';
export type { SpheroSensorSourceOptions } from './nodes/SpheroSensorSource';
export { SpheroInputSource } from './nodes/SpheroInputSource';
export type { SpheroInputSourceOptions } from './nodes/SpheroInputSource';
