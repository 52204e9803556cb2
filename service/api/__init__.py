"""The HTTP service of affordance-irl: the FastAPI app and its routers, the service layer,
the model store and the CLI commands.

``create_app(settings)`` builds the app; ``affirl serve`` runs it on uvicorn.
"""
