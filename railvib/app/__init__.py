"""The application layer: the command line, above the thesis.

Nothing below this package imports it (``tests/test_layers.py``): the
thesis layer (``railvib.thesis``) is the thesis as a document, and the
commands that run and report on it are applications of it.

* :mod:`railvib.app.main`: ``python -m railvib COMMAND``, the list of
  commands and the dispatch;
* :mod:`railvib.app.scorecard_cli`: ``python -m railvib scorecard``, the
  scorecard's rows (:mod:`railvib.thesis.rows`) selected and printed.
"""
