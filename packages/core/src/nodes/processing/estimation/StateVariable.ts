/**
 * The names of the variables a motion model can hold, in robot_localization's order: position
 * (m), orientation (rad, yaw counter-clockwise about +Z), body-frame linear velocity (m/s),
 * angular velocity (rad/s) and body-frame linear acceleration (m/s^2).
 */
export type StateVariable =
    'x' | 'y' | 'z' | 'roll' | 'pitch' | 'yaw' | 'vx' | 'vy' | 'vz' | 'vroll' | 'vpitch' | 'vyaw' | 'ax' | 'ay' | 'az';

/** Every state variable, in robot_localization's order. */
export const STATE_VARIABLES: readonly StateVariable[] = [
    'x',
    'y',
    'z',
    'roll',
    'pitch',
    'yaw',
    'vx',
    'vy',
    'vz',
    'vroll',
    'vpitch',
    'vyaw',
    'ax',
    'ay',
    'az',
];

/** The state variables that are angles (wrapped to (-pi, pi]). */
export const ANGLE_VARIABLES: readonly StateVariable[] = ['roll', 'pitch', 'yaw'];

/** Wrap an angle to (-pi, pi]. */
export function wrapAngle(a: number): number {
    if (a > -Math.PI && a <= Math.PI) return a;
    const twoPi = 2 * Math.PI;
    let r = a - twoPi * Math.floor((a + Math.PI) / twoPi);
    if (r <= -Math.PI) r += twoPi;
    return r;
}
