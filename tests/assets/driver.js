// Runs calls on a module of assets/ for tests/assets: argv[2] is the module, stdin a JSON list of
// [function name, ...arguments]; stdout the JSON list of results (typed arrays as plain arrays;
// -0, NaN, Infinity as the strings "-0", "NaN", "Infinity").
"use strict";
const math = require(process.argv[2]);
let input = "";
process.stdin.on("data", (chunk) => { input += chunk; });
process.stdin.on("end", () => {
    const results = JSON.parse(input).map(([name, ...args]) => {
        const out = math[name](...args);
        return ArrayBuffer.isView(out) ? Array.from(out) : out;
    });
    // -0, NaN and the infinities, which JSON has no numbers for, as strings.
    const exact = (key, v) => (typeof v === "number" && (Object.is(v, -0) || !Number.isFinite(v)) ? String(Object.is(v, -0) ? "-0" : v) : v);
    process.stdout.write(JSON.stringify(results, exact));
});
