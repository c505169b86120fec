"""Sub-commands of ``vep``: each module defines HELP, add_arguments(parser) and run(args)."""
