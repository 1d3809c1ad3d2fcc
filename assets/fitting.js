// The fitting page's upload guard: files the server would not take are held back in the browser
// and named on the page, instead of failing silently (dcc.Upload drops a file above max_size
// without a word; several files that add up past the server's request cap get a 413 nobody sees).
window.dash_clientside = Object.assign({}, window.dash_clientside, {
    inerterlab_fitting: {
        // limits: {upload: id, rejected: store id, max_file: bytes, max_batch: bytes}. Installed
        // once per window (capture phase, before the upload widget sees the files).
        installUploadGuard: function (limits) {
            if (!limits) {
                return window.dash_clientside.no_update;
            }
            window.inerterlabFittingLimits = limits;
            if (!window.inerterlabFittingGuard) {
                window.inerterlabFittingGuard = true;
                const describe = (f) => ({name: f.name, size: f.size});
                const guard = function (event) {
                    const lim = window.inerterlabFittingLimits;
                    const target = event.target;
                    if (!lim || !target || !target.closest || !target.closest("#" + lim.upload)) {
                        return;
                    }
                    const list = Array.from((event.dataTransfer && event.dataTransfer.files) || target.files || []);
                    if (!list.length) {
                        return;
                    }
                    const big = list.filter((f) => f.size > lim.max_file);
                    const kept = list.filter((f) => f.size <= lim.max_file);
                    const total = kept.reduce((sum, f) => sum + f.size, 0);
                    let together = [];
                    if (kept.length > 1 && total > lim.max_batch) {
                        // One request would carry them all, above the server's cap: none is sent.
                        event.preventDefault();
                        event.stopPropagation();
                        if (target.type === "file") {
                            target.value = "";
                        }
                        together = kept;
                    }
                    if (big.length || together.length) {
                        window.dash_clientside.set_props(lim.rejected, {data: {
                            files: big.map(describe), together: together.map(describe), at: Date.now()}});
                    }
                };
                document.addEventListener("change", guard, true);
                document.addEventListener("drop", guard, true);
            }
            return true;
        }
    }
});
