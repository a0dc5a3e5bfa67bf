import { expect } from 'chai';
import { ensureWebBundle, RF_MIN_BUNDLE, WORKER_MIN_BUNDLE, FUSION_MIN_BUNDLE, UPSTREAM_MIN_BUNDLE } from './bundle';
import { formatReport, sizeReport } from './sizeReport';

/**
 * The size budget of the minified browser bundle of @openhps/core (issue 12): 150 KB minified and
 * 45 KB gzipped. The RF positioning algorithms and their linear algebra are the add-on bundle
 * `openhps-core-rf.min.js` (src/web/rf.ts), which has a budget of its own.
 */
export const BUDGET = { minified: 150 * 1024, gzip: 45 * 1024 };
/**
 * 13.5 KB gzipped since MultilaterationNode's weighted-centroid fallback for colinear references
 * joined it (issue 18); 42 KB / 14 KB since RelativeAngle (angle of arrival, 1.3 KB) moved here
 * from the core bundle with TriangulationNode, to keep the core within its 150 KB (issue 21).
 */
export const RF_BUDGET = { minified: 42 * 1024, gzip: 14 * 1024 };
/**
 * The Web Worker add-on. 32 KB since the worker-side modules (WorkerTimeService,
 * WorkerDataServiceDriver, ServiceProxy: what only a worker runs) moved out of the core bundle into
 * it: a page with both files loads the same bytes, a page without workers 2 KB less.
 */
export const WORKER_BUDGET = { minified: 32 * 1024, gzip: 10.5 * 1024 };
/**
 * The fusion add-on (issue 18): the state estimator with its motion models and linear algebra, the
 * filters and IMU processing that the core bundle leaves out, the calibrated camera's
 * PerspectivePlaneSpace and RelativePositionFilter (44 KB since those two joined it), and the
 * unscented Kalman filter beside the extended one (48 KB / 15 KB since it joined: it added 3.3 KB),
 * and RelativeVelocity, which left the core bundle with the upstream compatibility of issue 21
 * (50 KB / 16 KB).
 */
export const FUSION_BUDGET = { minified: 50 * 1024, gzip: 16 * 1024 };
/**
 * The upstream 1.x compatibility add-on (issue 21): the deprecated names, upstream's data types,
 * its remote transport layer, trajectories, graph drawing, ModelSerializer, ActuatorObject and
 * the distance functions. 50.9 KB / 15.4 KB when this budget was set; a page that does not port
 * upstream code does not load it.
 */
export const UPSTREAM_BUDGET = { minified: 52 * 1024, gzip: 16 * 1024 };

describe('@openhps/core browser bundle size', function () {
    this.timeout(300_000);
    let report: ReturnType<typeof sizeReport>;
    let rf: ReturnType<typeof sizeReport>;
    let worker: ReturnType<typeof sizeReport>;
    let fusion: ReturnType<typeof sizeReport>;
    let upstream: ReturnType<typeof sizeReport>;

    before(function () {
        report = sizeReport(ensureWebBundle());
        rf = sizeReport(RF_MIN_BUNDLE);
        worker = sizeReport(WORKER_MIN_BUNDLE);
        fusion = sizeReport(FUSION_MIN_BUNDLE);
        upstream = sizeReport(UPSTREAM_MIN_BUNDLE);
        // The tree maps as tables, in the test output.
        console.log(formatReport(report).replace(/^/gm, '      '));
        console.log(formatReport(rf).replace(/^/gm, '      '));
        console.log(formatReport(worker).replace(/^/gm, '      '));
        console.log(formatReport(fusion).replace(/^/gm, '      '));
    });

    it('attributes every byte to a source', function () {
        for (const r of [report, rf, worker, fusion]) {
            const sum = r.groups.reduce((a, g) => a + g.bytes, 0);
            expect(sum).to.equal(r.bytes);
            // the UMD wrapper and the bundle-URL recorder: a small share of the core, at most 1.5 KB of an add-on
            expect(r.groups.find((g) => g.name === '(unmapped)')!.bytes).to.be.below(Math.max(0.02 * r.bytes, 1536));
        }
    });

    it('keeps Node-only modules out', function () {
        const sources = report.sources.concat(rf.sources).join('\n');
        expect(sources).to.not.match(
            /microtime|worker_threads|WorkerPool|WorkerHandle|WorkerRunner|worker\/environment|worker\/bootstrap|worker\/WorkerNode\.ts/,
        );
        // the worker add-on has the pool and the environment-neutral runner, not the Node.js parts
        expect(worker.sources.join('\n')).to.not.match(
            /microtime|worker_threads|WorkerRunner\.ts|worker\/environment|worker\/bootstrap|worker\/WorkerNode\.ts/,
        );
        expect(worker.sources.join('\n')).to.match(/WorkerPool\.ts/);
        // WorkerNode is the browser stub (rollup.config.mjs), which throws WorkerNotSupportedError.
        expect(require('fs').readFileSync(report.file, 'utf8')).to.include('runs on Web Workers with the worker add-on');
    });

    it('splits the RF positioning algorithms into the add-on, which takes everything else from the core bundle', function () {
        expect(report.sources.filter((s) => /processing\/rf\/|math\/linalg\//.test(s))).to.deep.equal([]);
        expect(
            rf.sources.filter(
                (s) => /^src\//.test(s) && !/processing\/rf\/|math\/linalg\/|web\/rf\.ts|position\/RelativeAngle\.ts/.test(s),
            ),
        ).to.deep.equal([]);
        expect(rf.sources.filter((s) => /node_modules/.test(s) && !/tslib/.test(s))).to.deep.equal([]);
    });

    it(`is at most ${BUDGET.minified / 1024} KB minified`, function () {
        expect(report.bytes, `${(report.bytes / 1024).toFixed(1)} KB`).to.be.at.most(BUDGET.minified);
    });

    it(`is at most ${BUDGET.gzip / 1024} KB gzipped`, function () {
        expect(report.gzip, `${(report.gzip / 1024).toFixed(1)} KB`).to.be.at.most(BUDGET.gzip);
    });

    it(`the worker add-on is at most ${WORKER_BUDGET.minified / 1024} KB minified and ${WORKER_BUDGET.gzip / 1024} KB gzipped`, function () {
        expect(worker.bytes, `${(worker.bytes / 1024).toFixed(1)} KB`).to.be.at.most(WORKER_BUDGET.minified);
        expect(worker.gzip, `${(worker.gzip / 1024).toFixed(1)} KB`).to.be.at.most(WORKER_BUDGET.gzip);
    });

    it(`keeps the state estimator and the filters in the fusion add-on (at most ${FUSION_BUDGET.minified / 1024} KB minified and ${FUSION_BUDGET.gzip / 1024} KB gzipped)`, function () {
        // what src/web/fusion.ts moves out of the core bundle, besides the estimator and its linear algebra
        const moved =
            /processing\/filters\/((EMA|LP|HP|Kalman|PositionKalman)FilterNode|RelativePositionFilter)\.ts|data\/position\/RelativeVelocity\.ts|processing\/(VelocityCalculation|AccuracyModifier|AccelerationProcessing)Node\.ts|data\/object\/sensors\.ts|data\/space\/PerspectivePlaneSpace\.ts/;
        expect(report.sources.filter((s) => /processing\/estimation\//.test(s) || moved.test(s))).to.deep.equal([]);
        expect(
            fusion.sources.filter(
                (s) => /^src\//.test(s) && !/processing\/estimation\/|math\/linalg\/|web\/fusion\.ts/.test(s) && !moved.test(s),
            ),
        ).to.deep.equal([]);
        expect(fusion.bytes, `${(fusion.bytes / 1024).toFixed(1)} KB`).to.be.at.most(FUSION_BUDGET.minified);
        expect(fusion.gzip, `${(fusion.gzip / 1024).toFixed(1)} KB`).to.be.at.most(FUSION_BUDGET.gzip);
    });

    it(`the RF add-on is at most ${RF_BUDGET.minified / 1024} KB minified and ${RF_BUDGET.gzip / 1024} KB gzipped`, function () {
        expect(rf.bytes, `${(rf.bytes / 1024).toFixed(1)} KB`).to.be.at.most(RF_BUDGET.minified);
        expect(rf.gzip, `${(rf.gzip / 1024).toFixed(1)} KB`).to.be.at.most(RF_BUDGET.gzip);
    });

    it(`the upstream compatibility add-on is at most ${UPSTREAM_BUDGET.minified / 1024} KB minified and ${UPSTREAM_BUDGET.gzip / 1024} KB gzipped`, function () {
        expect(upstream.bytes, `${(upstream.bytes / 1024).toFixed(1)} KB`).to.be.at.most(UPSTREAM_BUDGET.minified);
        expect(upstream.gzip, `${(upstream.gzip / 1024).toFixed(1)} KB`).to.be.at.most(UPSTREAM_BUDGET.gzip);
    });
});
