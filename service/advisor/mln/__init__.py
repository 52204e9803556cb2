"""The Advisor's Markov logic networks, on top of pracmln.

- :mod:`~service.advisor.mln.evidence`: SCAE summaries and O-PrO facts as ground evidence,
  marginals back as actions and affordances;
- :mod:`~service.advisor.mln.model`: an MLN's declarations; requests checked and made
  canonical; possible worlds counted;
- :mod:`~service.advisor.mln.inference`: the engine the Advisor queries, exact or MC-SAT
  marginals, cached, under a time limit;
- :mod:`~service.advisor.mln.compiled_network`: a network ground once, for exact marginals
  and learning statistics by sparse matrix products;
- :mod:`~service.advisor.mln.weight_learning`: a template's formula weights fitted to
  training databases;
- :mod:`~service.advisor.mln.from_demonstrations`: the action and affordance networks
  learned from labelled demonstrations;
- :mod:`~service.advisor.mln.pracmln_adapter`: the one module that imports pracmln, with its
  workarounds.
"""
