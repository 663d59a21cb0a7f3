"""``python -m skinnerlab`` runs the command line."""

from skinnerlab.cli import main

main()
