export * from './SpheroDataObject';
export * from './SpheroSensorSource';
export * from './SpheroInputSource';
