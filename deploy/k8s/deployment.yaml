# frogger-server replicas. Every replica computes the same content-addressed model ids, so any
# pod can serve any call; a pod that has not cached a model answers NOT_FOUND and the client
# registers it again. Probes use Kubernetes' native gRPC probe (grpc.health.v1, k8s >= 1.24).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: frogger
  labels:
    app.kubernetes.io/name: frogger
spec:
  replicas: 3
  selector:
    matchLabels:
      app.kubernetes.io/name: frogger
  template:
    metadata:
      labels:
        app.kubernetes.io/name: frogger
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      # SIGTERM drains in-flight work (--drain-timeout 30 s) before the pod goes.
      terminationGracePeriodSeconds: 40
      containers:
        - name: frogger-server
          image: frogger-server:latest
          imagePullPolicy: IfNotPresent
          args:
            - --address=0.0.0.0:50051
            - --metrics-address=0.0.0.0:9464
            - --threads=4
            - --cache-mb=2048
            - --drain-timeout=30
          ports:
            - name: grpc
              containerPort: 50051
            - name: metrics
              containerPort: 9464
          readinessProbe:
            grpc:
              port: 50051
            initialDelaySeconds: 2
            periodSeconds: 5
          livenessProbe:
            grpc:
              port: 50051
            initialDelaySeconds: 10
            periodSeconds: 10
            failureThreshold: 3
          resources:
            # CPU is what refinement needs; threads = the CPU limit keeps workers busy.
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              cpu: "4"
              memory: 3Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
