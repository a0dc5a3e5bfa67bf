// Stryker only, package remote (stryker.config.mjs): finds or starts the MQTT broker of the remote
// specs (testServices.mqtt(): the broker on 127.0.0.1:1883, else a private Mosquitto or aedes)
// while the test runner initialises, before any run is timed.
//
// Stryker loads the spec files once per test runner process and runs mocha again for every
// mutant, hooks included. testServices.mqtt() answers once per process, so only the first mutant
// run of every runner would pay for the broker (a private one starts in 0.1 to 2 s on the shared
// machine, inside that mutant's limit); here it is awaited while the runner initialises, which
// Stryker does not time. A replaced runner is killed with its process tree, a private broker
// included. The broker specs that cannot share it are left out of the run (stryker.config.mjs).
import { testServices } from '../../test/services';

export const mochaHooks = async (): Promise<Record<string, never>> => {
    await testServices.mqtt();
    return {};
};
