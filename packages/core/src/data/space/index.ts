export * from './ReferenceSpace';
export * from './PerspectivePlaneSpace';
