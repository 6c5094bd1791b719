"""The exceptions of the softservo package (the C++ host raises them too)."""


class Error(RuntimeError):
    """Any softservo error; str() is one readable line."""


class PluginError(Error):
    """A plugin library that cannot be loaded, or a component name that no library has."""


class ConfigError(Error, ValueError):
    """A pipeline file, an override or a parameter value that is wrong, at file:line:column.

    ``file`` is the pipeline file (or ``"--set KEY=VALUE"`` for an override);
    ``line`` and ``column`` are 1-based (0 when the error is about the whole
    file); ``message`` is the text without the location.
    """

    def __init__(self, message, file="", line=0, column=0):
        self.message = message
        self.file = file
        self.line = line
        self.column = column
        where = f"{file}:{line}:{column}" if line > 0 else file
        super().__init__(f"{where}: {message}" if where else message)
