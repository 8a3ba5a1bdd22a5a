"""The one error type that bad configuration raises: it names the key and the value."""


class ConfigError(ValueError):
    """A configuration value is wrong; the message names the key and the value."""

    def __init__(self, key: str, value, problem: str):
        self.key, self.value, self.problem = key, value, problem
        super().__init__(f"{key}={value!r}: {problem}")


class NumericalFailure(RuntimeError):
    """A computation had no solution at this state (a singular system, an infeasible QP).

    A rollout that meets one, a LinAlgError or an ArithmeticError ends as "failed" with the
    reason; any other exception in a task or controller is a programming error and is raised.
    """


class ConfigFileError(ConfigError):
    """A config file (or a command-line override) that cannot be read as a config: the message
    names the file and what is wrong with it, not a key's value."""

    def __init__(self, where: str, problem: str):
        ValueError.__init__(self, f"{where}: {problem}")
        self.key, self.value, self.problem = where, None, problem
