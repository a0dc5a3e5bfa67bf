export * from './VelocityProcessingNode';
export * from './VelocityCalculationNode';
export * from './AccuracyModifierNode';
export * from './filters';
export * from './AccelerationProcessingNode';
export * from './CalibrationNode';
