import { sizeReport } from './_szr';
const r = sizeReport(process.argv[2]) as any;
console.log(r.files.map((f: any) => `${f.bytes} ${f.name}`).join('\n'));
