// /ride: a parameter's slider and text box follow each other in the browser (no server round
// trip). A text that does not parse leaves the slider where it is; the server names the problem.
window.dash_clientside = Object.assign({}, window.dash_clientside, {
    ride: {
        syncSliderText: function (sliderValue, textValue) {
            const noUpdate = window.dash_clientside.no_update;
            const trigger = window.dash_clientside.callback_context.triggered_id;
            if (trigger && trigger.type === "ride-slider") {
                if (sliderValue === null || sliderValue === undefined) {
                    return [noUpdate, noUpdate];
                }
                return [noUpdate, String(Number(sliderValue.toPrecision(6)))];
            }
            const text = textValue === null || textValue === undefined ? "" : String(textValue).trim();
            const number = Number(text.replace(",", "."));
            if (text === "" || !Number.isFinite(number)) {
                return [noUpdate, noUpdate];
            }
            return [number, noUpdate];
        }
    }
});
