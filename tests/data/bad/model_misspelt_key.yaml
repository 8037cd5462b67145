# A misspelt field (line 7): 'intertia'.
format: flexmb-model
version: 1
bodies:
  - name: B1
    mass: 100
    intertia: [10, 10, 10]
hinges:
  - {name: H1, type: free, parent: B0, child: B1}
