export * from './DataObject';
export * from './SensorObject';
export * from './sensors';
export * from './DataObjectBinding';
