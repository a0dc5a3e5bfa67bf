export * from './DataObject';
export * from './SensorObject';
export * from './sensors';
export * from './ChangeLog';
export * from './DataObjectBinding';
