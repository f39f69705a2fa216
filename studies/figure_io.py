"""Figures written whole or not at all: into a partial file beside the target, then renamed
over it (atomic on POSIX within one file system), so that a killed or failing plot never
leaves a truncated PNG or SVG where a reader expects a figure."""
import os


def save_whole(fig, path, **kwargs):
    ext = os.path.splitext(path)[1].lstrip(".")
    partial = path + ".partial"
    try:
        fig.savefig(partial, format=ext, **kwargs)
        os.replace(partial, path)
    finally:
        if os.path.exists(partial):
            os.remove(partial)
