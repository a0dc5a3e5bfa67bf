export * from './base';
export * from './processing/rf';
// not in the RF add-on bundle (size budget): the offline calibration is in the upstream add-on
export * from './processing/rf/PathLossCalibration';
export * from './processing/estimation';
