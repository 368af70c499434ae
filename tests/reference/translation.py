#!/usr/bin/env python3
"""Independent reference values for the worked example (rational-motion, docs/maths.md §10).

Recomputes, with code that shares nothing with the Rust crates, the spherical closed
form (3)-(5), the four translational methods (a)-(d) and the coupled variant on the
five-position example, and the kink of a body point at the junction:

- numpy for the spherical part and for the Hermite bases (solved as confluent
  Vandermonde systems, not built from Lagrange polynomials as the poly crate does);
- mpmath.quad at 30 digits for every entry of the integrals of F;
- numpy.linalg for the systems (10), (11) and the assembled coupled system.

The values printed are the `spec::independent` constants of crates/testkit.
Needs: python3 with numpy and mpmath (pip install numpy mpmath). Takes a few minutes.
Not run by CI.
"""
import numpy as np
from mpmath import mp, mpf
np.set_printoptions(precision=15)
def qt(s):
    q = np.array([s+np.cos(np.pi*s/4), s**3, s+np.sin(np.pi*s/4), np.sqrt(s*s+1)])
    return q
def dq(s):
    return np.array([1-np.pi/4*np.sin(np.pi*s/4), 3*s*s, 1+np.pi/4*np.cos(np.pi*s/4), s/np.sqrt(s*s+1)])
def unit(s):
    q=qt(s); n=np.linalg.norm(q); d=dq(s)
    return q/n, d/n - q*np.dot(q,d)/n**3
def alphas(Q,U):
    A=np.column_stack([U[0],Q[0],Q[1],Q[2],U[1],U[2]])
    def det_rm(i,j):
        cols=[c for c in range(6) if c not in (i-1,j-1)]
        return np.linalg.det(A[:,cols])
    a0=[det_rm(6,j+1) for j in range(5)]
    a1=[det_rm(1,j+1) for j in range(1,6)]
    return a0,a1
def solve(Q,U):
    a0,a1=alphas(Q,U)
    A0=lambda j:a0[j]; A1=lambda j:a1[j-1]
    arg=-A0(3)*A1(4)/(A0(4)*A1(1)); u=np.cbrt(arg); t2=u/(1+u); rho=t2/(1-t2)
    l2=-(1-t2)**3*A1(2)/A1(1)-t2**3*A0(2)/A0(3)
    phi=[rho**2*A0(0)/A0(3), 1/l2*t2**2/(1-t2)*A0(4)/A0(3), rho**-2*A0(0)/A1(1)]
    mu=[-rho**2*A0(1)/A0(3)-(2+t2)/t2, t2**2/(1-t2)*A0(2)/A0(3)+l2*(2-3*t2)/(t2*(1-t2)), rho**-2*A1(3)/A1(1)+(3-t2)/(1-t2)]
    return a0,a1,t2,l2,phi,mu
def cubic(Q,U,phi,mu):
    V1=mu[0]*Q[0]+phi[0]*U[0]; V3=mu[2]*Q[2]+phi[2]*U[2]
    a0=Q[0]; a1=V1; a2=3*(Q[2]-Q[0])-2*V1-V3; a3=2*(Q[0]-Q[2])+V1+V3
    return [a0,a1,a2,a3]

# ---- translational part ----
# Independent reference for maths §5: Hermite bases by solving confluent Vandermonde
# systems (numpy), integrals by mpmath.quad at 30 digits, systems by numpy.
from mpmath import mp, mpf, quad
mp.dps = 30
P = np.polynomial.polynomial

def qt_c(s):
    b=np.pi*s/3; l=np.log(s+1); root=np.sqrt(s*s+1)
    C=3*np.array([l*np.sin(b), l*np.cos(b), root])
    dC=3*np.array([np.sin(b)/(s+1)+l*np.pi/3*np.cos(b), np.cos(b)/(s+1)-l*np.pi/3*np.sin(b), s/root])
    return C, dC/np.linalg.norm(dC)

def hermite_basis(t2, deg):
    nodes=[0.0,t2,1.0]; n=deg+1
    rows=[]
    for x in nodes: rows.append([x**k for k in range(n)])
    for x in nodes: rows.append([k*x**(k-1) if k>0 else 0.0 for k in range(n)])
    if deg==6: rows.append([k*(k-1)*t2**(k-2) if k>1 else 0.0 for k in range(n)])
    V=np.array(rows)
    return np.linalg.solve(V, np.eye(n))  # column j = coefficients of basis j

def segment_data(ss):
    Q=[];U=[];C=[];D=[]
    for s in ss:
        a,b=unit(s); Q.append(a); U.append(b); c,d=qt_c(s); C.append(c); D.append(d)
    a0,a1,t2,l2,phi,mu=solve(Q,U)
    cub=cubic(Q,U,phi,mu)  # monomial coefficient quaternions
    r=np.zeros(7)
    for j in range(4):
        for k in range(4): r[j+k]+=cub[j]@cub[k]
    return dict(t2=t2,phi=phi,r=r,C=np.array(C),D=np.array(D),cub=cub)

def ev(c,t,der=0):
    return P.polyval(t, P.polyder(c,der) if der else c)

def basis_functions(seg, deg):
    t2=seg['t2']; r=seg['r']; phi=seg['phi']; H=hermite_basis(t2,deg)
    nodes=[0.0,t2,1.0]
    fs=[]
    for i in range(3):
        x=nodes[i]
        fs.append(ev(r,x)*H[:,i]+ev(r,x,1)*H[:,i+3])
    for i in range(3):
        x=nodes[i]
        fs.append(phi[i]*ev(r,x)*H[:,i+3])
    if deg==6: fs.append(H[:,6])
    return fs

def gram(seg, fs):
    r=seg['r']; K=len(fs)
    rr=[mpf(x) for x in r]
    cc=[[mpf(x) for x in f] for f in fs]
    def pv(c,t,d):
        # value / derivatives of polynomial with mpf coefficients
        s=mpf(0)
        for k in range(d,len(c)):
            f=1
            for j in range(d): f*= (k-j)
            s+=c[k]*f*t**(k-d)
        return s
    def d12(t):
        R=pv(rr,t,0); R1=pv(rr,t,1); R2=pv(rr,t,2)
        out=[]
        for c in cc:
            v=pv(c,t,0); v1=pv(c,t,1); v2=pv(c,t,2)
            out.append((v1/R - R1*v/R**2, v2/R - 2*R1*v1/R**2 + (2*R1**2 - R2*R)*v/R**3))
        return out
    I1=np.zeros((K,K)); I2=np.zeros((K,K))
    for a in range(K):
        for b in range(a,K):
            I1[a,b]=I1[b,a]=float(quad(lambda t: d12(t)[a][0]*d12(t)[b][0], [0,1]))
            I2[a,b]=I2[b,a]=float(quad(lambda t: d12(t)[a][1]*d12(t)[b][1], [0,1]))
    return I1,I2

def local_system(seg, I1, I2, delta, deg):
    F=delta*I1+(1-delta)*I2
    C=seg['C']; d=seg['D']
    Dm=np.array([[d[i]@d[j]*F[i+3,j+3] for j in range(3)] for i in range(3)])
    g=np.array([-sum(d[k]@C[i]*F[i,k+3] for i in range(3)) for k in range(3)])
    if deg==5: return Dm,g
    H=np.column_stack([d[i]*F[i+3,6] for i in range(3)])
    h=-sum(F[i,6]*C[i] for i in range(3))
    K=np.zeros((6,6)); K[:3,:3]=Dm; K[:3,3:]=H.T; K[3:,:3]=H; K[3:,3:]=F[6,6]*np.eye(3)
    return K,np.concatenate([g,h])

def energy(seg, I1, I2, A, delta):
    G=np.array([[A[a]@A[b] for b in range(len(A))] for a in range(len(A))])
    e1=np.sum(G*I1); e2=np.sum(G*I2)
    return delta*e1+(1-delta)*e2

def columns(seg, x, deg):
    C=seg['C']; d=seg['D']
    A=[C[0],C[1],C[2]]+[x[i]*d[i] for i in range(3)]
    if deg==6: A.append(x[3:6])
    return A

delta=0.5
# single segment, all methods
seg=segment_data([0,1,2])
for deg in (5,6):
    fs=basis_functions(seg,deg); I1,I2=gram(seg,fs)
    M,rhs=local_system(seg,I1,I2,delta,deg); x=np.linalg.solve(M,rhs)
    print("deg",deg,"x",x.tolist(),"E",repr(energy(seg,I1,I2,columns(seg,x,deg),delta)))
    if deg==5:
        print("fixed E", repr(energy(seg,I1,I2,columns(seg,np.ones(3),5),delta)))
        # deg4 (9)
        t2=seg['t2']; r=seg['r']; phi=seg['phi']; C=seg['C']; d=seg['D']
        R=[ev(r,x) for x in (0,t2,1)]; R1=[ev(r,x,1) for x in (0,t2,1)]
        Mm=np.column_stack([phi[0]*R[0]*t2*(1-t2)**3*d[0], phi[1]*R[1]*t2*(1-t2)*d[1], phi[2]*R[2]*t2**3*(1-t2)*d[2]])
        b=-(2*R[0]*(1+t2)*(1-t2)**3+R1[0]*t2*(1-t2)**3)*C[0]-(2*R[1]*(2*t2-1)+R1[1]*t2*(1-t2))*C[1]-(2*R[2]*t2**3*(t2-2)+R1[2]*t2**3*(1-t2))*C[2]
        b4=np.linalg.solve(Mm,b); print("deg4 beta",b4.tolist(),"E",repr(energy(seg,I1,I2,columns(seg,b4,5),delta)))

# five positions: local and coupled
segs=[segment_data([0,0.5,1]), segment_data([1,1.5,2])]
for deg in (5,6):
    sysl=[]; Etot=0; betas=[]
    for sg in segs:
        fs=basis_functions(sg,deg); I1,I2=gram(sg,fs); sg['I']=(I1,I2)
        M,rhs=local_system(sg,I1,I2,delta,deg); x=np.linalg.solve(M,rhs); sysl.append((M,rhs))
        Etot+=energy(sg,I1,I2,columns(sg,x,deg),delta); betas.append(x)
    print("five local deg",deg,"E",repr(Etot),"junction betas",betas[0][2],betas[1][0])
    # coupled: variables beta_0..beta_4 (+ e per segment)
    nb=5; ne=3*len(segs) if deg==6 else 0; n=nb+ne
    A=np.zeros((n,n)); bb=np.zeros(n)
    for k,(M,rhs) in enumerate(sysl):
        idx=[2*k,2*k+1,2*k+2]+([nb+3*k,nb+3*k+1,nb+3*k+2] if deg==6 else [])
        for a,ia in enumerate(idx):
            bb[ia]+=rhs[a]
            for b_,ib in enumerate(idx): A[ia,ib]+=M[a,b_]
    x=np.linalg.solve(A,bb)
    Etot=0
    for k,sg in enumerate(segs):
        xs=np.concatenate([x[2*k:2*k+3], x[nb+3*k:nb+3*k+3] if deg==6 else []])
        Etot+=energy(sg,*sg['I'],columns(sg,xs,deg),delta)
    print("five coupled deg",deg,"E",repr(Etot),"betas",x[:5].tolist())
    if deg==6: print(" e",x[5:].tolist())

# ---- kink at the junction (local degree 5 and 6) ----
def M(q):
    q0,q1,q2,q3=q
    return np.array([[q0*q0+q1*q1-q2*q2-q3*q3,2*(q1*q2-q0*q3),2*(q1*q3+q0*q2)],[2*(q1*q2+q0*q3),q0*q0-q1*q1+q2*q2-q3*q3,2*(q2*q3-q0*q1)],[2*(q1*q3-q0*q2),2*(q2*q3+q0*q1),q0*q0-q1*q1-q2*q2+q3*q3]])
def chi(q): return M(q)/(q@q)
Q,U=unit(1.0); h=1e-6
X=(chi(Q+h*U)-chi(Q-h*U))/(2*h)
b=1.0; c=np.array([np.sin(np.pi/3)/(2)+np.log(2)*np.pi/3*np.cos(np.pi/3), np.cos(np.pi/3)/2-np.log(2)*np.pi/3*np.sin(np.pi/3), 1/np.sqrt(2)])
d=c/np.linalg.norm(c)
p=np.array([1,0.5,-0.7])
for b3,b1 in [(2.9403469171187138, 3.7358240049250333),(2.9349566242616767, 3.759968004691319)]:
    v1=b3*d+X@p; v2=b1*d+X@p
    print(np.degrees(np.arccos(v1@v2/np.linalg.norm(v1)/np.linalg.norm(v2))))
