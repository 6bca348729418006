schema_version: 1
name: [unclosed
