export * from './DataSerializer';
export * from './DeserializationError';
export * from './SerializationError';
export * from './decorators';
export type { Constructor, MemberMetadata, ClassMetadata, TypeRegistry, TypeReference } from './metadata';
export { typeRegistry } from './metadata';
