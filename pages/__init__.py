"""The pages of the app, one module a page; app.register_pages() imports them (modules with a
leading "_" are helpers: figures, ids, models)."""
