// The sink that ends the paper's demonstrator model (listing "Demonstration model creation",
// `.to(new CSVDataSink(...)))`), copied verbatim between the markers; demo.spec.ts checks that it
// is verbatim, compiles it with tsc under a non-strict config (tsconfig.listing.json, as the
// listings are printed for), and runs it in a model.
import { DataFrame } from '@openhps/core';
import { CSVDataSink } from '../src';

export function paperSink(): CSVDataSink<DataFrame> {
	return (
		// ---- listing ----
		new CSVDataSink("position.csv", [
			{ id: "timestamp", title: "timestamp" },
			{ id: "x", title: "x" },
			{ id: "y", title: "y" },
		], (frame: DataFrame) => {
			return {
				timestamp: frame.createdTimestamp,
				x: frame.source.getPosition().toVector3().x,
				y: frame.source.getPosition().toVector3().y,
			};
		})
		// ---- end ----
	);
}
