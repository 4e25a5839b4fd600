"""What the benchmarks print about the machine they ran on."""
import platform


def cpu_name():
    """The CPU's model name (Linux /proc/cpuinfo), else what platform says."""
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "?"


def load():
    """The 1-minute load average, as a string ("?" where unknown)."""
    try:
        return open("/proc/loadavg").read().split()[0]
    except OSError:
        return "?"

