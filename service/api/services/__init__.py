"""The service layer behind the routes, one service per job: recognition, advice (with the
ontology), models and training; they share a :class:`~.context.ServiceContext` and the
request checks of :mod:`.checks`. :class:`service.api.backend.Backend` builds them."""
