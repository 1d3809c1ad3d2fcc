// The explorer in the browser (pages/explorer.py): slider/text sync, the address bar, and the DMF
// curves of S1 and S2 (or, for a ride measure, the output it is the RMS of) evaluated from the
// parameters on every move, so the figure follows the hand without a server round trip. The exact
// band peaks (the J of S1 and of S2) are computed here too (00-math.js's bandPeak, held to core's by
// the quick suite), drawn as markers that the curves pass through and written in the number cards
// in the same task: one redraw per change, and for J the server's answer (the same texts) changes
// nothing on the page. A ride measure's numbers (H2 norms) are the server's. The look (traces,
// axes, template) comes from pages/_explorer_figures.explorer_frame().
(function () {
    "use strict";

    // The number rule, the parameter check and the curves (DOM-free, tested against core: 00-math.js).
    const calc = window.inerterlabMath;

    // The band peaks' trace (pages/_explorer_figures.marker_trace) from calc.peakMarkers.
    function markerTrace(peaks, frame) {
        const m = peaks || {x: [], y: [], text: [], color: []};
        return Object.assign({}, frame.markers, {
            x: m.x, y: m.y, text: m.text, marker: Object.assign({}, frame.markers.marker, {color: m.color}),
        });
    }

    function build(v, xscale, yscale, measure, frame) {
        const logX = xscale === "log";
        const kind = frame.measures[measure] ? measure : "J";
        const band = calc.bandPeaks(v, frame.peak_rtol);
        const peaks = calc.peakMarkers(v, frame.peak_colors, frame.peak_rtol, band);
        // The grid with the peaks' frequencies in it (pages/_explorer_model.with_frequencies), so that
        // a curve passes through its marker however coarse the grid is beside a sharp resonance.
        const f = calc.withPoints(calc.frequencyAxis(v.fmin, v.fmax, logX, frame.n), peaks.x);
        const look = frame.measures[kind];
        const hover = function (name) {
            return name + "<br>%{x:.3f} Hz<br>" + look.hover + " %{y:.4g}<extra></extra>";
        };
        const data = [
            Object.assign({}, frame.curves[0], {x: f, hovertemplate: hover("S1"),
                y: calc.measureCurve(kind, v.m1, v.m2, v.k1, v.k2, v.c1, 0, f, frame.wk)}),
            Object.assign({}, frame.curves[1], {x: f, hovertemplate: hover("S2"),
                y: calc.measureCurve(kind, v.m1, v.m2, v.k1, v.k2, v.c2, v.b, f, frame.wk)}),
            // The band peaks mark J only: a ride measure is an RMS over all frequencies, not a peak.
            markerTrace(kind === "J" ? peaks : null, frame),
        ];
        return {data: data, kind: kind, numbers: kind === "J" ? calc.bandNumbers(v, frame.peak_rtol, band) : null};
    }

    // The figure's layout for the scales and the measure ``kind`` shown. A drag's moves do without it
    // (the page's width is a layout of the page to read, a millisecond a move).
    function layoutOf(xscale, yscale, kind, frame) {
        const layout = Object.assign({}, frame.layout, {
            xaxis: Object.assign({}, frame.layout.xaxis, {type: xscale === "log" ? "log" : "linear"}),
            yaxis: Object.assign({}, frame.layout.yaxis, {type: yscale === "log" ? "log" : "linear",
                title: Object.assign({}, frame.layout.yaxis.title, {text: frame.measures[kind].y})}),
            // Keeps a user's zoom while sliders move; a change of axis type resets it.
            uirevision: xscale + "-" + yscale + "-" + kind,
        });
        if (document.documentElement.clientWidth < frame.narrow_px) {
            layout.margin = frame.narrow.margin;
            layout.legend = Object.assign({}, layout.legend, frame.narrow.legend);
        }
        return layout;
    }

    // The four number cards (pages/explorer.CARDS); a text that is already there is not written again.
    function writeNumbers(texts, frame) {
        frame.cards.forEach(function (id, i) {
            const card = document.getElementById(id);
            if (card && card.textContent !== texts[i]) {
                card.textContent = texts[i];
            }
        });
    }

    // Whether the server's numbers (pages/explorer.numbers_data) are for what the page shows.
    function forShown(answer) {
        return Boolean(answer && shown.values && answer.measure === shown.measure
                       && shown.frame.names.every(function (name) { return answer.values[name] === shown.values[name]; }));
    }

    function graphDiv() {
        const gd = document.querySelector("#explorer-graph .js-plotly-plot");
        return gd && gd._fullLayout && window.Plotly ? gd : null;
    }

    // What the figure shows: the parameters, scales and frame it was drawn from.
    const shown = {key: null, values: null, xscale: "linear", yscale: "linear", measure: "J", frame: null,
                   gd: null, answer: null};

    // Draw unless the figure shows exactly this already. Once the graph is on the page plotly.js
    // redraws it directly (handing a figure to Dash would go through a React render of the
    // dcc.Graph first); before that the figure goes to Dash as the graph's prop.
    function show(values, xscale, yscale, measure, frame) {
        const key = JSON.stringify([values, xscale, yscale, measure]);
        const gd = graphDiv();
        // The same picture on the same plot: nothing to do. A page visited again has a new plot.
        if (key === shown.key && gd && gd === shown.gd) {
            return window.dash_clientside.no_update;
        }
        Object.assign(shown, {key: key, values: values, xscale: xscale, yscale: yscale, measure: measure,
                              frame: frame, gd: gd});
        // In a drag (see `drag` below) the curves only, of frame.drag_n points, on the axes as they are.
        const fast = Boolean(gd && drag.on && drag.gd === gd && drag.look === lookKey(xscale, yscale, measure));
        const fig = build(values, xscale, yscale, measure, fast ? Object.assign({}, frame, {n: frame.drag_n}) : frame);
        if (fig.numbers) {
            writeNumbers(fig.numbers, frame);
        } else if (forShown(shown.answer)) {
            writeNumbers(shown.answer.texts, frame);
        }
        if (gd) {
            drag.pending = drag.pending || fast;
            // In a drag, the curves and markers only, moved on the paths plotly.js drew (a full
            // redraw took 60-100 ms a move here, so the thumb itself lagged). The drag's end draws
            // the whole figure, its ranges found again.
            if (!(fast && fitsAxes(gd, fig.data, values) && movePaths(gd, fig.data))) {
                const layout = layoutOf(xscale, yscale, fig.kind, frame);
                if (fast) {
                    withRoom(gd, fig.data, layout, values);
                }
                window.Plotly.react(gd, fig.data, layout, gd._context);
            }
            return window.dash_clientside.no_update;
        }
        return {data: fig.data, layout: layoutOf(xscale, yscale, fig.kind, frame)};
    }

    // A slider dragged with the pointer: while it is in the hand show() draws the curves only, of
    // fewer points (frame.drag_n); when it is let go, the whole figure once, of frame.n points and
    // with the axes' ranges for the curves now shown. A change of scale, measure or width meanwhile
    // is drawn whole. ``band``: the frequency band of the last whole drawing; ``room``: whether
    // that drawing's y range is the drag's own (withRoom) rather than plotly.js's or the user's.
    const AT_REST = {on: false, gd: null, look: null, pending: false, band: null, room: false};
    const drag = Object.assign({}, AT_REST);

    // Room above the curves, as a part of what they span, when the drag draws the whole figure
    // because they left the y axis, and the least part of the y axis they must span: so that the
    // next moves fit again. A whole drawing is 33-120 ms of a drag; four sweeps of the bench's
    // (25 moves of 4 px each way) draw whole 2 times on k2, c1 or c2 and 7 on m_i so, against
    // 7-8 and 14 with a quarter's room and half the axis spanned, 10-20 with no room.
    const ROOM = 0.5, FILL = 0.3;

    // The curves' lowest and highest value on ``axis`` in its own units (decades on a log axis).
    function extent(axis, data) {
        let lo = Infinity, hi = -Infinity;
        data.slice(0, 2).forEach(function (trace) {
            trace.y.forEach(function (v) {
                if (Number.isFinite(v) && (axis.type !== "log" || v > 0)) {
                    lo = Math.min(lo, v);
                    hi = Math.max(hi, v);
                }
            });
        });
        return axis.type === "log" ? [Math.log10(lo), Math.log10(hi)] : [lo, hi];
    }

    // Whether the curves of ``data`` fill the axes as drawn: the x range the band's (the band of the
    // last whole drawing, or within 2 % of the range: a drag of fmin or fmax moves it; plotly.js pads
    // the range for the markers' size), and within the y range, spanning at least FILL of it. A zoom
    // of the user's is kept as it is.
    function fitsAxes(gd, data, values) {
        const xa = gd._fullLayout.xaxis, ya = gd._fullLayout.yaxis;
        const own = function (v) { return xa.type === "log" ? Math.log10(v) : v; };
        const f = data[0].x;
        const [x0, x1] = xa.range, width = x1 - x0;
        const sameBand = Boolean(drag.band) && drag.band[0] === values.fmin && drag.band[1] === values.fmax;
        const xFits = !xa.autorange || sameBand
            || (Math.abs(own(f[0]) - x0) <= 0.02 * width && Math.abs(own(f[f.length - 1]) - x1) <= 0.02 * width);
        const [lo, hi] = extent(ya, data), [y0, y1] = ya.range;
        const yFits = !(ya.autorange || drag.room) || (lo >= y0 && hi <= y1 && hi - lo >= FILL * (y1 - y0));
        return Number.isFinite(lo) && Number.isFinite(hi) && xFits && yFits;
    }

    // The whole figure drawn in a drag: its y range (unless the user's zoom) with ROOM above the curves.
    function withRoom(gd, data, layout, values) {
        drag.band = [values.fmin, values.fmax];
        const ya = gd._fullLayout.yaxis;
        const [lo, hi] = extent(ya, data);
        if ((ya.autorange || drag.room) && Number.isFinite(lo) && Number.isFinite(hi) && hi > lo) {
            const span = hi - lo;
            layout.yaxis = Object.assign({}, layout.yaxis, {autorange: false,
                                             range: [lo - 0.05 * span, hi + ROOM * span]});
            drag.room = true;
        }
    }

    // Put the curves and markers of ``data`` on the paths plotly.js drew for them, at the pixels its
    // axes give (c2p: the subplot's own pixels, a log axis's log taken): the points plotly.js's
    // animate without a redraw put there, without its defaults and transition machinery (a frame of
    // 500-point curves: 23-26 ms of main thread with animate, 5-6 ms so, painting included, at load 9;
    // tests/browser/test_explorer.py holds the two pictures equal). plotly.js's _fullData is left as
    // drawn last: nothing reads it in a drag, and the drag's end draws the whole figure.
    // False (nothing moved) when the figure does not hold one line a curve and a marker a peak.
    function movePaths(gd, data) {
        const xa = gd._fullLayout.xaxis, ya = gd._fullLayout.yaxis;
        const traces = gd.querySelectorAll(".cartesianlayer .subplot.xy .scatterlayer > g.trace");
        const lines = Array.from(traces).slice(0, 2).map(function (trace) {
            return trace.querySelectorAll("path.js-line");
        });
        const points = traces.length === 3 ? traces[2].querySelectorAll("path.point") : [];
        if (traces.length !== 3 || lines.some(function (line) { return line.length !== 1; })
            || points.length !== data[2].x.length) {
            return false;
        }
        lines.forEach(function (line, i) {
            line[0].setAttribute("d", linePath(data[i].x, data[i].y, xa, ya));
        });
        points.forEach(function (point, i) {
            point.setAttribute("transform", "translate(" + px(xa.c2p(data[2].x[i])) + "," + px(ya.c2p(data[2].y[i])) + ")");
        });
        return true;
    }

    // A pixel as plotly.js writes it (two decimals).
    function px(v) {
        return Math.round(v * 100) / 100;
    }

    // The SVG path of a curve on the axes xa, ya; a point with no pixel (NaN, a value <= 0 on a log
    // axis) breaks the line, as plotly.js's gaps do (connectgaps is off).
    function linePath(x, y, xa, ya) {
        const parts = [];
        let move = "M";
        for (let i = 0; i < x.length; i++) {
            const u = xa.c2p(x[i]), v = ya.c2p(y[i]);
            if (Number.isFinite(u) && Number.isFinite(v)) {
                parts.push(move + px(u) + "," + px(v));
                move = "L";
            } else {
                move = "M";
            }
        }
        return parts.join("");
    }

    // What a drag's moves must share with its start to be drawn on the axes as they are; the window's
    // width (a resize draws whole) rather than the page's, which is a layout to read each move.
    function lookKey(xscale, yscale, measure) {
        return [xscale, yscale, measure, window.innerWidth].join("|");
    }

    document.addEventListener("pointerdown", function (event) {
        const target = event.target;
        if (target && target.closest && target.closest(".explorer-controls .param-row") && graphDiv()) {
            Object.assign(drag, {on: true, gd: graphDiv(), look: lookKey(shown.xscale, shown.yscale, shown.measure),
                                 pending: false, room: false,
                                 band: shown.values ? [shown.values.fmin, shown.values.fmax] : null});
        }
    }, true);

    function dragEnded() {
        if (!drag.on) {
            return;
        }
        const redraw = drag.pending && shown.values && graphDiv() === drag.gd;
        Object.assign(drag, AT_REST);
        if (redraw) {
            shown.key = null;  // draw it whole, though it shows these values
            show(shown.values, shown.xscale, shown.yscale, shown.measure, shown.frame);
        }
    }

    document.addEventListener("pointerup", dragEnded, true);
    document.addEventListener("pointercancel", dragEnded, true);

    // The text boxes (typing, presets, the optimiser), an axis scale or the measure shown changed.
    function figure(texts, xscale, yscale, measure, frame) {
        watchSliders();
        const values = frame && texts ? calc.parseValues(texts, frame) : null;
        if (!values) {
            return window.dash_clientside.no_update;  // the server names the problem
        }
        // While a thumb is in the hand, Dash's renderer brings its values a few moves late: drawing
        // them would draw the curves of a moment ago (and twice a move); the observer draws the hand's.
        // A typed value beyond the slider's range is not behind the hand: the thumb is clamped.
        const hand = thumbInHand();
        const range = hand && frame.sliders[hand.name];
        const typed = hand && values[hand.name];
        if (hand && typed >= range[0] && typed <= range[1] && typed !== sliderNumber(hand.value)) {
            return window.dash_clientside.no_update;
        }
        return show(values, xscale, yscale, measure || "J", frame);
    }

    // A slider's number as its text box shows it (6 significant digits) and the curves take it.
    function sliderNumber(value) {
        return Number(value.toPrecision(6));
    }

    // The explorer's slider thumb that has the focus (keys, or a drag, which focuses it) and the
    // value it shows; null when none has.
    function thumbInHand() {
        const thumb = document.activeElement;
        if (!thumb || !thumb.matches || !thumb.matches(".explorer-controls .param-row [role=slider]")) {
            return null;
        }
        const value = Number(thumb.getAttribute("aria-valuenow"));
        return Number.isFinite(value) ? {name: thumb.closest(".param-row").dataset.param, value: value} : null;
    }

    // A slider moved: the curves are redrawn at once from its value and the other parameters shown.
    // Called when the slider's thumb changes on the page (watchSliders), before Dash's renderer
    // has passed the value through the slider/text callback and the text box's own callback, which
    // would add two passes through the renderer to every key press; and from that callback itself
    // for a thumb not in the hand.
    function slid(name, value) {
        const text = String(sliderNumber(value));
        if (shown.values && graphDiv()) {
            const values = Object.assign({}, shown.values);
            values[name] = Number(text);
            if (calc.inRange(values[name], shown.frame.params[name]) && values.fmin < values.fmax) {
                show(values, shown.xscale, shown.yscale, shown.measure, shown.frame);
            }
        }
        return text;
    }

    // Watch the thumbs' aria-valuenow: the slider writes it when React renders the new value, in the
    // same task as the key press or pointer move; the observer runs right after (a microtask). Only
    // a thumb in the hand (focused: keys, or a drag, which focuses it) counts: a thumb moved because
    // a value was typed may be clamped to the slider's range, and the text box is right then.
    function watchSliders() {
        const controls = document.querySelector(".explorer-controls");
        if (!controls || controls.__explorerWatched) {
            return;
        }
        controls.__explorerWatched = true;
        new MutationObserver(function (mutations) {
            mutations.forEach(function (mutation) {
                const thumb = mutation.target;
                const row = thumb.closest(".param-row");
                const value = Number(thumb.getAttribute("aria-valuenow"));
                if (row && thumb === document.activeElement && Number.isFinite(value)) {
                    slid(row.dataset.param, value);
                }
            });
        }).observe(controls, {subtree: true, attributes: true, attributeFilter: ["aria-valuenow"]});
    }

    // A key on a thumb: draw the value the slider is about to take before it takes it (the slider
    // and Dash then spend a few milliseconds getting there; the observer above finds the figure
    // already showing it). The slider's rule (Radix's: a step, ten with Shift or Page keys, snapped
    // to the step from the minimum, clamped); any other key just waits for the observer.
    const BACK = ["ArrowLeft", "ArrowDown", "PageDown"];
    const STEP = ["ArrowLeft", "ArrowRight", "ArrowUp", "ArrowDown", "PageUp", "PageDown"];

    function decimals(x) {
        const text = String(x);
        return text.includes(".") ? text.split(".")[1].length : 0;
    }

    document.addEventListener("keydown", function (event) {
        const thumb = event.target;
        if (!STEP.includes(event.key) || event.altKey || event.ctrlKey || event.metaKey
            || !thumb.matches || !thumb.matches(".explorer-controls .param-row [role=slider]")
            || thumb.hasAttribute("data-disabled") || !shown.values || !graphDiv()) {
            return;
        }
        const name = thumb.closest(".param-row").dataset.param;
        const range = shown.frame.sliders[name];
        const value = Number(thumb.getAttribute("aria-valuenow"));
        if (!range || !Number.isFinite(value)) {
            return;
        }
        const [lo, hi, step] = range;
        const size = step * (event.shiftKey || event.key.startsWith("Page") ? 10 : 1);
        const moved = value + (BACK.includes(event.key) ? -size : size);
        const snapped = Number((Math.round((moved - lo) / step) * step + lo).toFixed(decimals(step)));
        slid(name, Math.min(hi, Math.max(lo, snapped)));
    }, true);

    window.dash_clientside = Object.assign({}, window.dash_clientside);
    window.dash_clientside.explorer = {
        figure: figure,
        // The server's numbers: written while the page shows what they are for (for J the same
        // texts are there already); an answer to an earlier key press is kept, not written.
        numbers: function (answer) {
            shown.answer = answer;
            if (forShown(answer)) {
                writeNumbers(answer.texts, shown.frame);
            }
        },
        // One parameter's slider and text box follow each other. A text that does not parse leaves
        // the slider where it is; the server names the problem.
        syncSliderText: function (sliderValue, textValue) {
            const noUpdate = window.dash_clientside.no_update;
            const trigger = window.dash_clientside.callback_context.triggered_id;
            if (trigger && trigger.type === "explorer-slider") {
                if (sliderValue === null || sliderValue === undefined) {
                    return [noUpdate, noUpdate];
                }
                const hand = thumbInHand();
                // A thumb in the hand is drawn as it moves (the observer); this value may be behind it.
                if (hand && hand.name === trigger.param) {
                    return [noUpdate, String(sliderNumber(sliderValue))];
                }
                return [noUpdate, slid(trigger.param, sliderValue)];
            }
            const number = calc.parseNumber(textValue);
            return Number.isFinite(number) ? [number, noUpdate] : [noUpdate, noUpdate];
        },
    };
}());
