"""The browser viewer: a FastAPI app (``app.py``) and one page with its assets
(``static/``), all served from the package, so the page works with no network."""
