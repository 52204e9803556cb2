"""The HTTP service of affordance-irl: FastAPI app, backend, model store, CLI commands.

``create_app(settings)`` builds the app; ``affirl serve`` runs it on uvicorn.
"""
