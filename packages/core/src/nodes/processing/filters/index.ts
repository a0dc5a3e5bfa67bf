export * from './PropertyFilterNode';
export * from './SMAFilterNode';
export * from './EMAFilterNode';
export * from './LPFilterNode';
export * from './HPFilterNode';
export * from './KalmanFilterNode';
export * from './PositionKalmanFilterNode';
export * from './RelativePositionFilter';
