"""``python -m railvib COMMAND [options]``: see :mod:`railvib.app.main` (``--help`` lists them)."""

from .app.main import main

if __name__ == "__main__":
    raise SystemExit(main())
