"""Subcommands of the dexplore CLI, one module each."""
import argparse


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Shows an option's default in --help only when it has a real one (not None, False or [])."""

    def _get_help_string(self, action):
        if action.default in (None, False, [], argparse.SUPPRESS) or "%(default)" in (action.help or ""):
            return action.help
        return super()._get_help_string(action)


def rebuild_argv(args, command: str, positional=()) -> list:
    """The command line of parsed ``args`` of ``command`` (to re-run it in a private network namespace):
    ``positional`` values first, then every option that differs from its default, --private-net left out."""
    argv = [command, *positional]
    for action in args._parser._actions:
        if not action.option_strings or action.dest in ("help", "private_net"):
            continue
        value = getattr(args, action.dest, None)
        flag = action.option_strings[-1]
        if isinstance(action, argparse._StoreTrueAction):
            if value:
                argv.append(flag)
        elif isinstance(action, argparse._AppendAction):
            for item in value or []:
                argv += [flag, str(item)]
        elif value is not None and value != action.default:
            argv += [flag, str(value)]
    return argv
