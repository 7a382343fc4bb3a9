"""The library's names of enum values (<mofb/names.h>, mofb_enum_*): the one spelling that the
command-line tool, exported reports and this package share, so that a name one of them writes
is a name the others read. Each table maps name -> value."""
from typing import Dict

from . import capi


def names(kind: int) -> Dict[str, int]:
    """Every name of the mofb_enum_kind `kind`, in value order."""
    table = {}
    for i in range(capi.mofb_enum_count(kind)):
        value, name = capi.mofb_enum_entry(kind, i)
        table[name] = value
    return table


def by_value(kind: int) -> Dict[int, str]:
    return {value: name for name, value in names(kind).items()}
