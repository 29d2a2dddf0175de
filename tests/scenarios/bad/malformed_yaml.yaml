# Bad scenario: broken YAML (an unclosed flow list).
# expect: line 5, column 1: malformed YAML (did not find expected node content); fix the YAML syntax
factory: {name: x, max_makespan: 3}
teams: [
