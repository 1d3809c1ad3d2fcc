// Callbacks of the shell and of every page that run in the browser (the explorer's are in explorer.js).
window.dash_clientside = Object.assign({}, window.dash_clientside, {
    inerterlab: {
        // The navbar's menu on a narrow screen: its button toggles it, following a link closes it.
        toggleMenu: function (nClicks, pathname, isOpen) {
            const trigger = window.dash_clientside.callback_context.triggered_id;
            return trigger === "app-navbar-toggler" ? !isOpen : false;
        },
        // The address bar carries the last good parameters without a page reload: replaceState
        // does not notify Dash's router, so the page is not rebuilt on every slider move.
        writeQuery: function (query) {
            if (!query) {
                return window.dash_clientside.no_update;
            }
            if (window.location.search !== query) {
                window.history.replaceState(window.history.state, "", window.location.pathname + query);
            }
            return window.location.origin + window.location.pathname + query;
        },
        // The SVG download beside a figure (the toolbar's camera saves PNG).
        downloadSvg: function (nClicks, graphId, filename) {
            if (!nClicks) {
                return window.dash_clientside.no_update;
            }
            const graph = document.getElementById(graphId);
            const plot = graph && graph.querySelector(".js-plotly-plot");
            if (plot && window.Plotly) {
                window.Plotly.downloadImage(plot, {format: "svg", filename: filename});
            }
            return window.dash_clientside.no_update;
        }
    }
});
