// Runs calls on modules of assets/ for tests/assets, one node for the whole session: each stdin line
// is a JSON request {"module": path, "calls": [[function name, ...arguments], ...]}, answered by one
// stdout line, the JSON list of results (typed arrays as plain arrays; -0, NaN, Infinity as the
// strings "-0", "NaN", "Infinity"), or {"error": message} when a call threw.
"use strict";
const readline = require("readline");

// -0, NaN and the infinities, which JSON has no numbers for, as strings.
const exact = (key, v) => (typeof v === "number" && (Object.is(v, -0) || !Number.isFinite(v)) ? String(Object.is(v, -0) ? "-0" : v) : v);

readline.createInterface({ input: process.stdin, terminal: false }).on("line", (line) => {
    let answer;
    try {
        const { module, calls } = JSON.parse(line);
        const math = require(module);
        answer = calls.map(([name, ...args]) => {
            const out = math[name](...args);
            return ArrayBuffer.isView(out) ? Array.from(out) : out;
        });
    } catch (err) {
        answer = { error: String(err && err.stack || err) };
    }
    process.stdout.write(JSON.stringify(answer, exact) + "\n");
});
