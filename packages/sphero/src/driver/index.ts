export * from './SpheroTimeoutError';
export * from './SpheroResponseError';
export * from './SpheroHeading';
export * from './SpheroDriver';
export * from './SpheroSensorStream';
