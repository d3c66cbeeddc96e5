# The wire schema; see issue 2.
