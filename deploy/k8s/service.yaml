# Headless Service: DNS returns every ready pod's address, so a client with
# target "dns:///frogger-headless:50051" and round_robin balances calls over all replicas
# (a normal ClusterIP Service would pin each long-lived HTTP/2 connection to one pod).
apiVersion: v1
kind: Service
metadata:
  name: frogger-headless
  labels:
    app.kubernetes.io/name: frogger
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: frogger
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
    - name: metrics
      port: 9464
      targetPort: metrics
