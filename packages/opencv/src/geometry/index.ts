export * from './XY';
export * from './Point2';
export * from './Vec2';
export * from './Homography';
export * from './assertQuadrilateral';
export * from './solveHomography';
