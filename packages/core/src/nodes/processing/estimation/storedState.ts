import type { EstimatorInput } from './EstimatorInput';
import { historyProblem } from './EstimatorHistory';
import { StateVariable } from './StateVariable';

/*
 * The per-object state of a StateEstimationNode as its NodeDataService keeps it, and the check of
 * a state read back from there (a database kept from a run with another motion model or inputs,
 * or written by something else). The history inside it has a module of its own: EstimatorHistory.
 */

/** A control input's command: input index, time, state indices, values. @internal */
export interface Command {
    input: number;
    t: number;
    idx: number[];
    u: number[];
}

/** A differential input's reference: its last measurement (time, variables, values, variances). @internal */
export interface Reference {
    t: number;
    vars: StateVariable[];
    z: number[];
    r: number[];
}

/** The per-object state kept in the NodeDataService (plain numbers, so any driver can store it). @internal */
export interface ObjectState {
    t: number;
    x: number[];
    P: number[];
    seq: number;
    /**
     * The updates kept for late measurements, flattened into one array of numbers (cheap to copy
     * and to store): per update `t, seq, k, w, idx[k], z[k], R[k*k], threshold (-1: Infinity),
     * x[n], P[n*n]` (state after the update); see EstimatorHistory.
     */
    history: number[];
    /** False while only differential references are known (nothing to estimate from yet). */
    initialised: boolean;
    references: Record<string, Reference>;
    /**
     * The control inputs' commands, in time order: input index, time, state indices, values. Each
     * is in force from its time until the same input's next one; they are kept as long as the
     * history, so that a re-predicted interval uses the commands in force over it.
     */
    commands?: Command[];
}

/** Whether `a` is an array of numbers (of `length` numbers, when given). */
const isNumbers = (a: unknown, length?: number): boolean =>
    Array.isArray(a) && (length === undefined || a.length === length) && a.every((v) => typeof v === 'number');

/**
 * What is wrong with a stored state for n state variables and these inputs, or undefined when it
 * is a state of such an estimator: its fields, references (each under `input:<i>` of a
 * differential input i) and commands here, its history by {@link historyProblem}. @internal
 */
export function stateProblem(s: ObjectState, n: number, inputs: readonly Pick<EstimatorInput, 'differential'>[]): string | undefined {
    if (typeof s !== 'object') return `it is ${JSON.stringify(s)}`;
    if (typeof s.t !== 'number' || typeof s.seq !== 'number' || typeof s.initialised !== 'boolean')
        return 'its t, seq or initialised is missing';
    if (!isNumbers(s.x, n)) return `its state is not ${n} numbers`;
    if (!isNumbers(s.P, n * n)) return `its covariance is not ${n * n} numbers`;
    if (typeof s.references !== 'object' || s.references === null) return 'its references are missing';
    for (const [key, r] of Object.entries(s.references)) {
        if (typeof r?.t !== 'number' || !Array.isArray(r.vars) || !isNumbers(r.z) || !isNumbers(r.r)) return 'a reference is malformed';
        // input:<i> as the node writes it (not input:01 or input:1e1), of a differential input i
        const i = Number(key.slice('input:'.length));
        if (`input:${i}` !== key || !inputs[i]?.differential)
            return `its reference ${JSON.stringify(key)} is not one of a differential input`;
    }
    if (s.commands !== undefined) {
        if (!Array.isArray(s.commands)) return 'its commands are not an array';
        for (const c of s.commands)
            if (
                !Number.isInteger(c?.input) ||
                c.input < 0 ||
                c.input >= inputs.length ||
                typeof c.t !== 'number' ||
                !isNumbers(c.idx) ||
                !c.idx.every((i) => Number.isInteger(i) && i >= 0 && i < n) ||
                !isNumbers(c.u, c.idx.length)
            )
                return 'a command is malformed';
    }
    return historyProblem(s.history, n);
}
