"""``python -m railstab ARGS``: the command line (as the ``railstab`` script)."""

from railstab.cli import main

if __name__ == "__main__":
    main()
