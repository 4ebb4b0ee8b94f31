# Who may reach the frogger pods: gRPC (50051) only from pods labelled
# frogger.io/client: "true" in this namespace, metrics (9464) only from the namespace labelled
# kubernetes.io/metadata.name: monitoring (Prometheus). Everything else is dropped, and the
# pods open no connections themselves (the server needs none; DNS included). Needs a network
# plugin that enforces NetworkPolicy (Calico, Cilium, ...; kind's default kindnet does not).
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: frogger
  labels:
    app.kubernetes.io/name: frogger
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/name: frogger
  policyTypes:
    - Ingress
    - Egress
  ingress:
    - from:
        - podSelector:
            matchLabels:
              frogger.io/client: "true"
      ports:
        - protocol: TCP
          port: 50051
    - from:
        - namespaceSelector:
            matchLabels:
              kubernetes.io/metadata.name: monitoring
      ports:
        - protocol: TCP
          port: 9464
  egress: []
