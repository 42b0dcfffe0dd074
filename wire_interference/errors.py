"""The one error type of the core: an input that names what is wrong with it."""


class InputError(ValueError):
    """
    A rejected input, with the name of the parameter (or argument) at fault.

    ``str(error)`` reads ``"<parameter>: <problem>"``; the CLI prints it and exits 2, the node
    returns it as the reason of a rejected parameter update.
    """

    def __init__(self, parameter, problem):
        super().__init__(f'{parameter}: {problem}')
        self.parameter = parameter
        self.problem = problem
