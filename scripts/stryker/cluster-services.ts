// Stryker only, package cluster (stryker.config.mjs): starts the private RabbitMQ node of the
// cluster specs while the test runner initialises, before any run is timed.
//
// Stryker loads the spec files once per test runner process and runs mocha again for every
// mutant, `before` hooks included. Starting the node in the specs' `before` (as the regular run
// does) put its 6 to 35 s start inside the first mutant run after every start of a test runner:
// that mutant timed out (its limit is 3 s plus 1.5 times its tests' own time, hooks not counted),
// a timed-out runner is replaced, and the next runner started a node again, on a machine busier with
// every one, until a start took longer than startRabbitMQ's 60 s. Here the node starts in
// mocha's root-hook plugin (awaited once, while the runner initialises, which Stryker does not
// time); testServices.rabbitmq() then resolves at once in the specs. A replaced runner is killed
// with its process tree, the node included; test/services removes its directory on the next start.
import { findRabbitMQ, testServices } from '../../test/services';

export const mochaHooks = async (): Promise<Record<string, never>> => {
    if (findRabbitMQ()) await testServices.rabbitmq();
    return {};
};
