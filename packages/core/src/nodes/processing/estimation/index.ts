export * from './StateVariable';
export * from './MotionModel';
export * from './MotionModel2D';
export * from './MotionModel3D';
export * from './EstimatorInput';
export * from './StateEstimationNode';
import './estimateShape';
export type { UnscentedOptions } from './UnscentedKalmanFilter';
