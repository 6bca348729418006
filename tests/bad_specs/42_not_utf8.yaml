name: ÿþ peg
