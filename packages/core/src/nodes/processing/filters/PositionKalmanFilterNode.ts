import { ObjectProcessingNode, ObjectProcessingNodeOptions } from '../../ObjectProcessingNode';
import { DataFrame } from '../../../data/DataFrame';
import { DataObject } from '../../../data/object/DataObject';
import { Accuracy1D } from '../../../data/values/Accuracy1D';
import { LinearVelocity } from '../../../data/values/LinearVelocity';
import { Quaternion } from '../../../math/Quaternion';
import { Vector3 } from '../../../math/Vector3';
import { LengthUnit, TimeUnit } from '../../../units';
import { NodeDataService } from '../../../services/NodeDataService';
import { NodeData } from '../../../services/NodeData';
import { ServiceNotFoundError } from '../../../utils/errors';
import { PushOptions } from '../../../graph/options';

/** Options of a {@link PositionKalmanFilterNode}. Distances in metres, times in seconds. */
export interface PositionKalmanFilterOptions extends ObjectProcessingNodeOptions {
    /**
     * Process noise: spectral density of the (white) acceleration, in m^2/s^3. Larger follows
     * manoeuvres faster, smaller smooths more. Default 0.5.
     */
    processNoise?: number;
    /** Standard deviation of the initial velocity, in m/s. Default 1. */
    initialVelocitySigma?: number;
    /**
     * Outlier rejection: a measurement whose squared Mahalanobis distance to the prediction exceeds
     * this is ignored (the prediction is output). Default 16.27 (chi-square, 3 degrees of freedom,
     * p = 0.999); set Infinity to accept everything.
     */
    mahalanobisThreshold?: number;
    /** Consecutive rejections after which the filter resets to the measurement (lost track). Default 5. */
    maxRejections?: number;
    /** Write the filtered velocity (in the object's frame) into the position. Default false. */
    updateVelocity?: boolean;
    /**
     * Predict on timeouts: every interval (in `predictionUnit`), objects without a new measurement
     * for that long are pushed again with their predicted position. Default off.
     */
    predictionInterval?: number;
    /** Unit of `predictionInterval`. Default milliseconds. */
    predictionUnit?: TimeUnit;
}

interface KFState {
    n: number;
    x: number[];
    P: number[][];
    t: number;
    rejections: number;
}

/**
 * A constant-velocity Kalman filter over 2D or 3D positions (per object; state kept in the
 * NodeDataService). Each measurement is weighted by its own accuracy (standard deviation, in the
 * position's accuracy unit), so precise sources pull harder than drifting ones; measurements
 * beyond a Mahalanobis threshold are rejected as outliers; optionally, objects are predicted
 * forward when no measurement arrives. The output accuracy is the filtered standard deviation.
 * This is the covariance-aware fusion that robot_localization's EKF offers.
 *
 * @example
 * ```ts
 * GraphBuilder.create()
 *   .from("video", "dead-reckoning")
 *   .via(new PositionKalmanFilterNode({ processNoise: 0.2, mahalanobisThreshold: 13.8 }))
 *   .to();
 * ```
 */
export class PositionKalmanFilterNode<In extends DataFrame = DataFrame> extends ObjectProcessingNode<In> {
    declare public options: PositionKalmanFilterOptions;
    /** Number of measurements rejected as outliers. */
    public rejected = 0;
    protected lastFrames = new Map<string, { frame: In; options?: PushOptions; t: number }>();
    protected stopPrediction?: () => void;

    constructor(options: PositionKalmanFilterOptions = {}) {
        super({ ...options }); // a copy; prediction does not make it break cycles (Node.breaksCycles: false unless given)
        this.on('build', () => {
            if (!this.model!.findDataService(NodeData)) throw new ServiceNotFoundError('PositionKalmanFilterNode needs a NodeDataService');
        });
        this.on('ready', () => {
            if (this.options.predictionInterval !== undefined) {
                this.stopPrediction = this.model!.timeService.setInterval(
                    () => this.predictAll(),
                    this.options.predictionInterval,
                    this.options.predictionUnit ?? TimeUnit.MILLISECOND,
                );
            }
        });
        this.on('destroy', () => this.stopPrediction?.());
    }

    public async process(frame: In, options?: PushOptions): Promise<In> {
        const out = await super.process(frame, options);
        if (this.options.predictionInterval !== undefined) {
            for (const o of frame.getObjects())
                if (o.position) this.lastFrames.set(o.uid, { frame, options, t: this.model!.timeService.now() });
        }
        return out;
    }

    private seconds(d: number): number {
        return this.model!.timeService.unit.convert(d, TimeUnit.SECOND);
    }

    public async processObject(object: DataObject): Promise<DataObject> {
        const p = object.position;
        if (!p) return object;
        const service = this.model!.findDataService<NodeDataService>(NodeData)!;
        const n = p.dimensions === 2 ? 2 : 3;
        const z = p.toVector3(LengthUnit.METER).toArray().slice(0, n);
        const sigma = Math.max(p.accuracy.valueIn(LengthUnit.METER as any), 1e-6);
        const R = diag(n, sigma * sigma);
        let s = await service.findData<KFState>(this.uid, object.uid);
        if (!s || s.n !== n) {
            s = init(n, z, sigma, this.options.initialVelocitySigma ?? 1, p.timestamp);
        } else {
            predict(s, Math.max(0, this.seconds(p.timestamp - s.t)), this.options.processNoise ?? 0.5);
            s.t = Math.max(s.t, p.timestamp);
            const y = z.map((v, i) => v - s!.x[i]);
            const S = add(block(s.P, n), R);
            const Si = inverse(S);
            const d2 = dot(y, mulVec(Si, y));
            if (d2 > (this.options.mahalanobisThreshold ?? 16.27)) {
                this.rejected++;
                s.rejections++;
                if (s.rejections >= (this.options.maxRejections ?? 5))
                    s = init(n, z, sigma, this.options.initialVelocitySigma ?? 1, p.timestamp);
            } else {
                s.rejections = 0;
                update(s, y, Si);
            }
        }
        await service.insertData(this.uid, object.uid, s);
        this.write(object, s);
        return object;
    }

    protected write(object: DataObject, s: KFState): void {
        const p = object.position!.clone();
        const n = s.n;
        p.fromVector({ x: s.x[0], y: s.x[1], z: n === 3 ? s.x[2] : 0 }, LengthUnit.METER);
        let variance = 0;
        for (let i = 0; i < n; i++) variance += s.P[i][i];
        p.accuracy = new Accuracy1D(LengthUnit.METER.convert(Math.sqrt(variance / n), p.unit), p.unit);
        if (this.options.updateVelocity) {
            const v = new Vector3(s.x[n], s.x[n + 1], n === 3 ? s.x[n + 2] : 0);
            if (p.orientation) v.applyQuaternion(new Quaternion().copy(p.orientation).invert());
            p.velocity.linear = new LinearVelocity().copy(v);
        }
        object.position = p;
    }

    /** Push predicted positions of objects that had no measurement for one prediction interval. */
    protected async predictAll(): Promise<void> {
        const time = this.model!.timeService;
        const now = time.now();
        const interval = time.toUnit(this.options.predictionInterval!, this.options.predictionUnit ?? TimeUnit.MILLISECOND);
        const service = this.model!.findDataService<NodeDataService>(NodeData)!;
        for (const [uid, last] of this.lastFrames) {
            if (now - last.t < interval) continue;
            const s = await service.findData<KFState>(this.uid, uid);
            if (!s) continue;
            const frame = last.frame.clone();
            const object = frame.getObjectByUID(uid);
            if (!object?.position) continue;
            predict(s, this.seconds(now - s.t), this.options.processNoise ?? 0.5);
            s.t = now;
            await service.insertData(this.uid, uid, s);
            this.write(object, s);
            object.position!.timestamp = now;
            frame.createdTimestamp = now;
            last.t = now;
            this.forward(frame, last.options);
        }
    }
}

function init(n: number, z: number[], sigma: number, vSigma: number, t: number): KFState {
    const P = zeros(2 * n);
    for (let i = 0; i < n; i++) {
        P[i][i] = sigma * sigma;
        P[n + i][n + i] = vSigma * vSigma;
    }
    return { n, x: [...z, ...new Array(n).fill(0)], P, t, rejections: 0 };
}

function predict(s: KFState, dt: number, q: number): void {
    if (dt <= 0) return;
    const n = s.n;
    for (let i = 0; i < n; i++) s.x[i] += dt * s.x[n + i];
    // P = F P F' + Q, with F = [[I, dt I], [0, I]]
    const P = s.P;
    const m = 2 * n;
    const FP = zeros(m);
    for (let i = 0; i < m; i++) for (let j = 0; j < m; j++) FP[i][j] = P[i][j] + (i < n ? dt * P[i + n][j] : 0);
    const out = zeros(m);
    for (let i = 0; i < m; i++) for (let j = 0; j < m; j++) out[i][j] = FP[i][j] + (j < n ? dt * FP[i][j + n] : 0);
    const q11 = (q * dt ** 3) / 3,
        q12 = (q * dt ** 2) / 2,
        q22 = q * dt;
    for (let i = 0; i < n; i++) {
        out[i][i] += q11;
        out[i][n + i] += q12;
        out[n + i][i] += q12;
        out[n + i][n + i] += q22;
    }
    s.P = out;
}

function update(s: KFState, y: number[], Si: number[][]): void {
    const n = s.n;
    const m = 2 * n;
    // K = P H' S^-1, H = [I 0]  ->  P H' is the first n columns of P
    const PHt = s.P.map((row) => row.slice(0, n));
    const K = PHt.map((row) => Si[0].map((_, j) => row.reduce((acc, v, k) => acc + v * Si[k][j], 0)));
    for (let i = 0; i < m; i++) s.x[i] += dot(K[i], y);
    // P = (I - K H) P
    const P = s.P;
    const out = zeros(m);
    for (let i = 0; i < m; i++)
        for (let j = 0; j < m; j++) {
            let kh = 0;
            for (let k = 0; k < n; k++) kh += K[i][k] * P[k][j];
            out[i][j] = P[i][j] - kh;
        }
    // keep it symmetric
    for (let i = 0; i < m; i++) for (let j = i + 1; j < m; j++) out[i][j] = out[j][i] = (out[i][j] + out[j][i]) / 2;
    s.P = out;
}

function zeros(m: number): number[][] {
    return Array.from({ length: m }, () => new Array(m).fill(0));
}

function diag(n: number, v: number): number[][] {
    const d = zeros(n);
    for (let i = 0; i < n; i++) d[i][i] = v;
    return d;
}

function block(P: number[][], n: number): number[][] {
    return P.slice(0, n).map((r) => r.slice(0, n));
}

function add(a: number[][], b: number[][]): number[][] {
    return a.map((r, i) => r.map((v, j) => v + b[i][j]));
}

function dot(a: number[], b: number[]): number {
    let s = 0;
    for (let i = 0; i < a.length; i++) s += a[i] * b[i];
    return s;
}

function mulVec(a: number[][], v: number[]): number[] {
    return a.map((r) => dot(r, v));
}

function inverse(a: number[][]): number[][] {
    const n = a.length;
    const m = a.map((r, i) => [...r, ...Array.from({ length: n }, (_, j) => (i === j ? 1 : 0))]);
    for (let c = 0; c < n; c++) {
        let pivot = c;
        for (let r = c + 1; r < n; r++) if (Math.abs(m[r][c]) > Math.abs(m[pivot][c])) pivot = r;
        [m[c], m[pivot]] = [m[pivot], m[c]];
        const d = m[c][c] || 1e-300;
        for (let j = 0; j < 2 * n; j++) m[c][j] /= d;
        for (let r = 0; r < n; r++) {
            if (r === c) continue;
            const f = m[r][c];
            if (f !== 0) for (let j = 0; j < 2 * n; j++) m[r][j] -= f * m[c][j];
        }
    }
    return m.map((r) => r.slice(n));
}
