"""The navlang grammar (`navlang.lark`), shipped inside the package as `navlang.grammar`."""
