"""Exceptions raised by lidar_refine. Messages are the C++ library's, as the command line prints them."""


class Error(Exception):
    """Base of every exception lidar_refine raises."""


class ParameterError(Error, ValueError):
    """A parameter or option is outside its documented range, or unknown (CLI exit status 2)."""


class InputError(Error, ValueError):
    """The input cannot be processed: wrong shape or dtype, NaN coordinates, an empty cloud, ..."""


class FileError(Error, OSError):
    """A file could not be read or written, or its content is malformed."""


class DeviceError(Error, RuntimeError):
    """No OpenCL device matched, or an OpenCL call or kernel build failed."""
